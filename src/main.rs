fn main() -> std::process::ExitCode {
    watchmaker::cli::main()
}
