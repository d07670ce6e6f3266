//! The window, for real: under Xvfb with Mesa's software Vulkan, `gui --screenshot` must write
//! a PNG of the window's size that shows the scene and the panel, a click on a robot
//! followed by E must make generation 1 of its mutants, and Export chosen must write the
//! ticked robots' bundles and their contact sheet. These need `xvfb-run`, `Xvfb` and
//! `xdotool` (`.ci/run` installs them and sets WATCHMAKER_GUI_TESTS=require); without them
//! the tests say so and pass, unless that variable asks for them.

use crate::Scratch;
use bevy::asset::RenderAssetUsages;
use bevy::image::{CompressedImageFormats, Image, ImageSampler, ImageType};
use std::collections::HashSet;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};
use watchmaker::view::WINDOW_SIZE;

fn have(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// The window tests take turns: llvmpipe on two cores renders one window at a few frames
/// per second, and three at once would starve each other.
static ONE_WINDOW_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// True when the display tools are here; false (after saying why) when they may be missing.
fn display_available() -> bool {
    let missing: Vec<&str> = ["xvfb-run", "Xvfb", "xdotool"]
        .into_iter()
        .filter(|t| !have(t))
        .collect();
    if missing.is_empty() {
        return true;
    }
    assert!(
        std::env::var("WATCHMAKER_GUI_TESTS").as_deref() != Ok("require"),
        "WATCHMAKER_GUI_TESTS=require but {missing:?} are not installed"
    );
    eprintln!(
        "skipped: {missing:?} not installed (apt-get install xvfb mesa-vulkan-drivers libvulkan1 xdotool)"
    );
    false
}

/// RGB pixels of a PNG the app wrote.
fn pixels(path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let image = Image::from_buffer(
        &bytes,
        ImageType::Extension("png"),
        CompressedImageFormats::NONE,
        true,
        ImageSampler::Default,
        RenderAssetUsages::default(),
    )
    .expect("a PNG");
    let data = image.data.clone().expect("pixels");
    let rgb = data.chunks_exact(4).map(|p| [p[0], p[1], p[2]]).collect();
    (image.width(), image.height(), rgb)
}

fn screenshot(dir: &Path, name: &str, extra: &[&str]) -> (u32, u32, Vec<[u8; 3]>) {
    let path = dir.join(name);
    let size = format!("-screen 0 {}x{}x24", WINDOW_SIZE.0, WINDOW_SIZE.1);
    let out = Command::new("xvfb-run")
        .args([
            "-a",
            "-s",
            &size,
            env!("CARGO_BIN_EXE_watchmaker"),
            "gui",
            "--screenshot",
        ])
        .arg(&path)
        .args(extra)
        .current_dir(dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "gui --screenshot failed: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    pixels(&path)
}

/// Pixels in the 3D view (left of the panel) that satisfy `test`.
fn count_in_scene(width: u32, rgb: &[[u8; 3]], test: impl Fn([i32; 3]) -> bool) -> usize {
    let scene_width = width as usize * 2 / 3;
    rgb.chunks(width as usize)
        .flat_map(|row| &row[..scene_width])
        .filter(|p| test(p.map(i32::from)))
        .count()
}

#[test]
fn the_overview_screenshot_shows_the_scene_and_the_panel() {
    if !display_available() {
        return;
    }
    let _turn = ONE_WINDOW_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = Scratch::new("gui-overview");
    let (w, h, rgb) = screenshot(dir.path(), "overview.png", &["--after-frames", "30"]);
    assert_eq!((w, h), WINDOW_SIZE, "the window's size");
    let colours: HashSet<[u8; 3]> = rgb.iter().copied().collect();
    assert!(colours.len() > 500, "only {} colours: blank?", colours.len());
    // The panel on the right is dark; the scene is light ground and sky.
    let panel_dark = rgb
        .chunks(w as usize)
        .flat_map(|row| &row[w as usize - 100..])
        .filter(|p| p.iter().all(|&c| c < 60))
        .count();
    assert!(
        panel_dark > (100 * h as usize) / 2,
        "no dark panel on the right: {panel_dark}"
    );
    // Hinges are orange, motors blue: the robots are there.
    let orange = count_in_scene(w, &rgb, |[r, g, b]| r > 150 && r - b > 90 && g > 60 && g < r - 30);
    let blue = count_in_scene(w, &rgb, |[r, g, b]| b > 120 && b - r > 60 && b - g > 20);
    assert!(
        orange > 50 && blue > 50,
        "hinge pixels {orange}, motor pixels {blue}"
    );
}

#[test]
fn the_replay_screenshot_shows_the_organism_and_the_table() {
    if !display_available() {
        return;
    }
    let _turn = ONE_WINDOW_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = Scratch::new("gui-replay");
    let args = ["--after-frames", "40", "--select", "6", "--replay-step", "6"];
    let (w, h, rgb) = screenshot(dir.path(), "replay.png", &args);
    assert_eq!((w, h), WINDOW_SIZE);
    // Robot 6 has ten stem cells at step 6: green cubes fill the view.
    let green = count_in_scene(w, &rgb, |[r, g, b]| g > 120 && g - r > 50 && g - b > 50);
    assert!(green > 2_000, "stem-cell pixels: {green}");
    // The replay panel along the bottom is dark, with the current row highlighted in blue.
    let bottom: Vec<[u8; 3]> = rgb[(h as usize - 150) * w as usize..].to_vec();
    let dark = bottom.iter().filter(|p| p.iter().all(|&c| c < 60)).count();
    assert!(dark > bottom.len() / 2, "no replay panel at the bottom");
}

/// The app under its own Xvfb display, its log read line by line.
/// How far the panel's red "physics cannot keep up" line (under the clock line, in the
/// panel's error colour) pushes what is below it down: its height, or 0 when it is not shown.
fn red_line(w: u32, rgb: &[[u8; 3]]) -> u32 {
    let red = (58..74)
        .flat_map(|y| (940..1190).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let [r, g, b] = rgb[(y * w + x) as usize];
            r > 150 && g < 110 && b < 110
        })
        .count();
    if red > 20 { 13 } else { 0 }
}

struct Window {
    xvfb: Child,
    app: Child,
    display: String,
    log: mpsc::Receiver<String>,
    seen: Vec<String>,
}

impl Window {
    fn open(dir: &Path) -> Window {
        Window::open_with(dir, &[])
    }

    /// `watchmaker gui --seed 1 --max-lines 9` and `extra` in `dir`, on a display of its
    /// own: seed 1's generation 0 without the window's line limit, the nine these tests
    /// know (robot 5 a chain along x, robots 2 and 4 with the cards where they click).
    fn open_with(dir: &Path, extra: &[&str]) -> Window {
        let mut args = vec!["--seed", "1", "--max-lines", "9"];
        args.extend_from_slice(extra);
        Window::launch(dir, &args)
    }

    /// `watchmaker gui` and `args` in `dir`, on a display of its own.
    fn launch(dir: &Path, args: &[&str]) -> Window {
        Window::launch_on(0, dir, args)
    }

    /// As [`Window::launch`], on display `screen` (0 or 1) of this test process's two, so
    /// that two windows can be open at once.
    fn launch_on(screen: u32, dir: &Path, args: &[&str]) -> Window {
        let display = format!(":{}", 90 + (std::process::id() % 400) * 2 + screen);
        let size = format!("{}x{}x24", WINDOW_SIZE.0, WINDOW_SIZE.1);
        let xvfb = Command::new("Xvfb")
            .args([display.as_str(), "-screen", "0", &size])
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_secs(2));
        let mut app = Command::new(env!("CARGO_BIN_EXE_watchmaker"))
            .arg("gui")
            .args(args)
            .env("DISPLAY", &display)
            .env("NO_COLOR", "1")
            .current_dir(dir)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let (send, log) = mpsc::channel();
        let stderr = app.stderr.take().unwrap();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                let _ = send.send(line);
            }
        });
        Window {
            xvfb,
            app,
            display,
            log,
            seen: Vec::new(),
        }
    }

    fn xdotool(&self, args: &[&str]) -> String {
        let out = Command::new("xdotool")
            .args(args)
            .env("DISPLAY", &self.display)
            .output()
            .unwrap();
        String::from_utf8_lossy(&out.stdout).trim().to_string()
    }

    /// Waits for the window to be drawing frames and taking keys; returns its X id.
    fn rendering(&mut self) -> String {
        assert!(
            self.wait_for("Creating new window", Duration::from_secs(60)),
            "no window: {:?}",
            self.seen
        );
        let id = self.xdotool(&["search", "--sync", "--name", "Watchmaker"]);
        let id = id.lines().next().unwrap_or_default().to_string();
        // F12 until a screenshot is saved: then frames are rendering and keys arrive.
        for _ in 0..20 {
            self.xdotool(&["windowfocus", &id]);
            self.xdotool(&["key", "F12"]);
            if self.wait_for("Screenshot saved", Duration::from_secs(5)) {
                return id;
            }
        }
        panic!("the window never rendered: {:?}", self.seen);
    }

    /// Presses F12 and returns the screenshot it saved, as a path relative to `dir`.
    fn screenshot(&mut self, id: &str) -> Option<String> {
        let before = self.seen.len();
        self.xdotool(&["windowfocus", id]);
        self.xdotool(&["key", "F12"]);
        let end = Instant::now() + Duration::from_secs(20);
        while Instant::now() < end {
            let saved = self.seen[before..].iter().find_map(|l| {
                l.split_once("Screenshot saved to ")
                    .map(|(_, p)| p.trim().to_string())
            });
            if saved.is_some() {
                return saved;
            }
            match self.log.recv_timeout(Duration::from_millis(200)) {
                Ok(line) => self.seen.push(line),
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => return None,
            }
        }
        None
    }

    /// Clicks the egui checkbox at (`x`, `y`) until a screenshot shows its tick: the first
    /// frames, while the robots are spawned, can be too slow to catch a click. `y` is where
    /// the box is without the panel's red "physics cannot keep up" line, which comes and
    /// goes with the machine's load and pushes everything below it down a row.
    fn tick(&mut self, id: &str, dir: &Path, x: u32, y: u32) {
        for _ in 0..12 {
            let Some(shot) = self.screenshot(id) else { continue };
            let (w, _, rgb) = pixels(&dir.join(shot));
            let at = y + red_line(w, &rgb);
            // The tick is drawn light (about 100 to 170) on the box's grey of 60.
            let light = (at - 5..at + 5)
                .flat_map(|py| (x - 5..x + 5).map(move |px| (px, py)))
                .filter(|&(px, py)| rgb[(py * w + px) as usize].iter().all(|&c| c > 90))
                .count();
            if light >= 10 {
                return;
            }
            self.click(id, x, at);
            // Off the box, which egui draws lighter while it is hovered.
            self.xdotool(&["mousemove", "--window", id, "1100", "705"]);
        }
        panic!("the box at ({x}, {y}) never ticked: {:?}", self.seen);
    }

    /// Clicks the button at (`x`, `y`) (placed as [`Window::tick`] places it) until the log
    /// says `done`.
    fn click_until(&mut self, id: &str, dir: &Path, x: u32, y: u32, done: &str) -> bool {
        for _ in 0..8 {
            let Some(shot) = self.screenshot(id) else { continue };
            let (w, _, rgb) = pixels(&dir.join(shot));
            self.click(id, x, y + red_line(w, &rgb));
            if self.wait_for(done, Duration::from_secs(10)) {
                return true;
            }
        }
        false
    }

    /// A click on an egui widget: the pointer brought there and left for a few frames, then
    /// pressed and released at once. egui counts a press as a click only if it is released
    /// within 0.8 s of the frame that saw the press, and llvmpipe's frames under load are
    /// slower than that: a held click was missed about one time in two.
    fn click(&self, id: &str, x: u32, y: u32) {
        self.xdotool(&["mousemove", "--window", id, &x.to_string(), &y.to_string()]);
        std::thread::sleep(Duration::from_millis(1000));
        self.xdotool(&["click", "1"]);
        std::thread::sleep(Duration::from_millis(1000));
    }

    /// Sends `keys` to the window and waits for the log line that says what they did.
    fn press(&mut self, id: &str, keys: &str, done: &str) {
        self.xdotool(&["windowfocus", id]);
        self.xdotool(&["key", keys]);
        assert!(
            self.wait_for(done, Duration::from_secs(30)),
            "{keys} did nothing: {:?}",
            self.seen
        );
    }

    /// Waits up to a minute for the window's title to be `title`: it follows the generation a
    /// frame after it is made (and autosaved), and a frame can take seconds under llvmpipe.
    fn titled(&self, id: &str, title: &str) {
        if !wait_until(Duration::from_secs(60), || {
            self.xdotool(&["getwindowname", id]) == title
        }) {
            let shown = self.xdotool(&["getwindowname", id]);
            panic!("the title is {shown:?}, not {title:?}");
        }
    }

    /// Waits up to `timeout` for a log line containing `text`.
    fn wait_for(&mut self, text: &str, timeout: Duration) -> bool {
        let end = Instant::now() + timeout;
        loop {
            if self.seen.iter().any(|l| l.contains(text)) {
                return true;
            }
            let left = end.saturating_duration_since(Instant::now());
            match self.log.recv_timeout(left) {
                Ok(line) => self.seen.push(line),
                Err(_) => return false,
            }
        }
    }
}

impl Drop for Window {
    fn drop(&mut self) {
        let _ = self.app.kill();
        let _ = self.app.wait();
        let _ = self.xvfb.kill();
        let _ = self.xvfb.wait();
    }
}

#[test]
fn clicking_a_robot_selects_it_and_e_breeds_its_mutants() {
    if !display_available() {
        return;
    }
    let _turn = ONE_WINDOW_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = Scratch::new("gui-click");
    let mut window = Window::open(dir.path());
    let id = window.rendering();
    // Let the robots land.
    std::thread::sleep(Duration::from_secs(5));
    // Robot 5 stands on the middle pad, at the middle of the 3D view; seed 1's robot 5 is a
    // chain along x, so some point on this line is one of its blocks.
    let mut selected = false;
    for x in (380..=540).step_by(12) {
        window.xdotool(&["mousemove", "--window", &id, &x.to_string(), "356"]);
        std::thread::sleep(Duration::from_millis(800));
        window.xdotool(&["click", "1"]);
        if window.wait_for("selected robot 5", Duration::from_secs(3)) {
            selected = true;
            break;
        }
    }
    assert!(selected, "no click selected robot 5: {:?}", window.seen);
    assert!(
        !window
            .seen
            .iter()
            .any(|l| l.contains("selected robot") && !l.contains("robot 5"))
    );
    window.press(&id, "e", "generation 1: nine mutants of robot 5");
    window.titled(&id, "Watchmaker - generation 1 (seed 1)");
}

#[test]
fn export_chosen_writes_each_ticked_robots_bundle_and_a_labelled_contact_sheet() {
    if !display_available() {
        return;
    }
    let _turn = ONE_WINDOW_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = Scratch::new("gui-export");
    let mut window = Window::open(dir.path());
    let id = window.rendering();
    // The "export" boxes of robots 2 and 4, then "Export chosen", where the 1280 x 720
    // window's panel puts them.
    window.tick(&id, dir.path(), 1214, 442);
    window.tick(&id, dir.path(), 1214, 606);
    assert!(
        window.click_until(&id, dir.path(), 1105, 158, "exported 2 robot(s)"),
        "no export: {:?}",
        window.seen
    );
    assert!(
        window.wait_for("contact sheet written to", Duration::from_secs(120)),
        "no sheet: {:?}",
        window.seen
    );
    let exports: Vec<_> = std::fs::read_dir(dir.path().join("saved_genomes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(exports.len(), 1, "{exports:?}");
    for name in ["robot2.glb", "robot4.stl", "robot4-steps.txt", "sheet.png"] {
        assert!(exports[0].join(name).is_file(), "no {name}");
    }
    assert!(!exports[0].join("robot1.ron").exists());
    let sheet = image::open(exports[0].join("sheet.png")).unwrap().to_rgb8();
    // Two 320 x 240 pictures side by side over their labels, each with a body in it.
    assert_eq!(sheet.width(), 2 * 320 + 3 * 4);
    assert!(sheet.height() > 240 + 8 + 20);
    for x0 in [4, 328] {
        let coloured = (x0..x0 + 320)
            .flat_map(|x| (4..244).map(move |y| (x, y)))
            .filter(|&(x, y)| {
                let [r, _, b] = sheet.get_pixel(x, y).0.map(i32::from);
                (r - b).abs() > 60
            })
            .count();
        assert!(coloured > 100, "tile at {x0} shows no hinge or motor");
    }
}

#[test]
fn render_draws_each_body_offscreen_and_tiles_a_sheet_without_replacing_files() {
    if !display_available() {
        return;
    }
    let _turn = ONE_WINDOW_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = Scratch::new("gui-render");
    let population = Command::new(env!("CARGO_BIN_EXE_watchmaker"))
        .args(["population", "--seed", "1", "--out", "gen"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(population.status.success());
    let render = || {
        Command::new("xvfb-run")
            .args([
                "-a",
                "-s",
                "-screen 0 640x480x24",
                env!("CARGO_BIN_EXE_watchmaker"),
                "render",
            ])
            .args([
                "gen/gen0-robot6.ron",
                "gen/gen0-robot8.ron",
                "--out",
                "pics",
                "--size",
                "200x150",
                "--sheet",
            ])
            .current_dir(dir.path())
            .output()
            .unwrap()
    };
    let first = render();
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let picture = image::open(dir.path().join("pics/gen0-robot8.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(picture.dimensions(), (200, 150));
    let rgb: Vec<[u8; 3]> = picture.pixels().map(|p| p.0).collect();
    // Robot 8 has two hinges and two motors: orange and blue pixels, on a light background.
    let warm = |p: &&[u8; 3]| i32::from(p[0]) > i32::from(p[2]) + 60;
    let cool = |p: &&[u8; 3]| i32::from(p[2]) > i32::from(p[0]) + 60;
    let (orange, blue) = (rgb.iter().filter(warm).count(), rgb.iter().filter(cool).count());
    assert!(orange > 20 && blue > 20, "orange {orange}, blue {blue}");
    let sheet = image::open(dir.path().join("pics/sheet.png")).unwrap().to_rgb8();
    // Two tiles side by side, 4 px of paper round each, a label strip under each picture.
    assert_eq!(sheet.width(), 412, "two tiles side by side");
    assert!(sheet.height() > 150 + 8 + 20, "no room for labels");
    let strip = |x0: u32| {
        (x0..x0 + 200)
            .flat_map(|x| (154..sheet.height()).map(move |y| (x, y)))
            .filter(|&(x, y)| sheet.get_pixel(x, y).0.iter().all(|&c| c < 100))
            .count()
    };
    assert!(strip(4) > 50 && strip(208) > 50, "a tile without its label");
    let second = render();
    assert!(second.status.success());
    assert!(String::from_utf8_lossy(&second.stdout).contains("gen0-robot8-1.png"));
    assert!(
        dir.path().join("pics/sheet-1.png").is_file(),
        "the first sheet is kept"
    );
    render_a_direct_genome(dir.path());
}

/// A direct genome's body (SPEC 11) pictured like any other: robot 2 of the direct seed 1
/// is three servos, so orange hinges and blue motors.
fn render_a_direct_genome(dir: &Path) {
    let run = |args: &[&str]| {
        let out = Command::new("xvfb-run")
            .args([
                "-a",
                "-s",
                "-screen 0 640x480x24",
                env!("CARGO_BIN_EXE_watchmaker"),
            ])
            .args(args)
            .current_dir(dir)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    };
    run(&[
        "population",
        "--encoding",
        "direct",
        "--seed",
        "1",
        "--out",
        "direct",
    ]);
    run(&[
        "render",
        "direct/gen0-robot2.ron",
        "--out",
        "direct-pics",
        "--size",
        "200x150",
    ]);
    let picture = image::open(dir.join("direct-pics/gen0-robot2.png"))
        .unwrap()
        .to_rgb8();
    let rgb: Vec<[u8; 3]> = picture.pixels().map(|p| p.0).collect();
    let orange = rgb
        .iter()
        .filter(|p| i32::from(p[0]) > i32::from(p[2]) + 60)
        .count();
    let blue = rgb
        .iter()
        .filter(|p| i32::from(p[2]) > i32::from(p[0]) + 60)
        .count();
    assert!(orange > 20 && blue > 20, "orange {orange}, blue {blue}");
}

#[test]
fn a_quick_ctrl_z_goes_back_to_the_previous_generation() {
    if !display_available() {
        return;
    }
    let _turn = ONE_WINDOW_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = Scratch::new("gui-undo");
    let mut window = Window::open(dir.path());
    let id = window.rendering();
    window.press(&id, "5", "selected robot 5");
    window.press(&id, "e", "generation 1: nine mutants of robot 5");
    // Ctrl pressed and released between two frames at llvmpipe's few frames a second.
    window.press(&id, "ctrl+z", "generation 0 again");
    window.titled(&id, "Watchmaker - generation 0 (seed 1)");
}

/// The plan of the automated runs below.
const SHORT_PLAN: [&str; 6] = [
    "--auto-generations",
    "2",
    "--auto-population",
    "3",
    "--auto-seconds",
    "6",
];

/// The window on generation 0 of seed 1 with an automated run from robot 5 started, and its
/// X id.
fn run_from_robot_5(dir: &Path) -> (Window, String) {
    let mut window = Window::open_with(dir, &SHORT_PLAN);
    let id = window.rendering();
    window.press(&id, "5", "selected robot 5");
    window.press(&id, "a", "automated run from robot 5 started: 9 evaluations");
    (window, id)
}

/// Evolve automatically (A) from robot 5 runs while the window goes on, and its best nine
/// become generation 1 made from robot 5; killed with SIGKILL right after, the autosaved
/// session holds that generation whole and regrows it.
#[test]
fn evolve_automatically_makes_a_generation_that_a_kill_does_not_lose() {
    if !display_available() {
        return;
    }
    let _turn = ONE_WINDOW_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = Scratch::new("gui-search");
    let (mut window, id) = run_from_robot_5(dir.path());
    assert!(
        window.wait_for(
            "the best of an automated run from robot 5",
            Duration::from_secs(900)
        ),
        "the run never ended: {:?}",
        window.seen
    );
    window.titled(&id, "Watchmaker - generation 1 (seed 1)");
    // SIGKILL: nothing gets to run on the way out.
    let _ = window.app.kill();
    let _ = window.app.wait();
    // The session file, not the lock the killed window left beside it.
    let file = session_files(dir.path()).remove(0);
    let session = watchmaker::files::load_session(&file).unwrap();
    let node = &session.nodes[session.current];
    let watchmaker::breeding::Origin::Searched {
        robot: Some(4), run, ..
    } = &node.origin
    else {
        panic!("the current generation is not the run's: {:?}", node.origin);
    };
    assert_eq!((node.generation, run.curve.len()), (1, 3));
    let regrown = session.regrow(session.current).unwrap();
    assert_eq!(regrown.robots()[0].genome, run.genomes[0].genome);
}

/// The folder of the run kept beside the window's autosaved session, once its state holds
/// generation `generation`.
fn run_folder_after(sessions: &Path, generation: u32) -> std::path::PathBuf {
    let wanted = format!("generation: {generation},");
    let mut found = None;
    let seen = wait_until(Duration::from_secs(900), || {
        found = std::fs::read_dir(sessions)
            .into_iter()
            .flatten()
            .flatten()
            .find(|e| {
                let path = e.path();
                path.extension().is_some_and(|x| x == "automated")
                    && std::fs::read_to_string(path.join("state.ron")).is_ok_and(|s| s.contains(&wanted))
            })
            .map(|e| e.path());
        found.is_some()
    });
    assert!(seen, "no run state of generation {generation}");
    found.unwrap()
}

/// An automated run killed (SIGKILL) with its window: the window reopened on the session
/// offers the run, Shift+A resumes it, and it makes the generation an uninterrupted run from
/// that robot makes.
#[test]
fn an_automated_run_killed_with_its_window_resumes_when_the_session_is_reopened() {
    use watchmaker::runs::search::{self, Search, Watch};
    if !display_available() {
        return;
    }
    let _turn = ONE_WINDOW_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = Scratch::new("gui-search-resume");
    let (window, _) = run_from_robot_5(dir.path());
    let folder = run_folder_after(&dir.path().join("saved_genomes/sessions"), 0);
    drop(window);
    let file = folder.with_extension("ron");
    let mut args = SHORT_PLAN.to_vec();
    let shown = file.display().to_string();
    args.extend(["--session", shown.as_str()]);
    let mut window = Window::launch(dir.path(), &args);
    let id = window.rendering();
    assert!(
        window.wait_for("Shift+A resumes it", Duration::from_secs(30)),
        "no offer: {:?}",
        window.seen
    );
    window.press(
        &id,
        "shift+a",
        "automated run from robot 5 of gen 0, stopped after generation",
    );
    assert!(
        window.wait_for(
            "the best of an automated run from robot 5",
            Duration::from_secs(900)
        ),
        "the resumed run never ended: {:?}",
        window.seen
    );
    window.titled(&id, "Watchmaker - generation 1 (seed 1)");
    wait_for_nodes(&file, 2);
    assert!(
        wait_until(Duration::from_secs(60), || !folder.exists()),
        "the finished run, saved, took its state away"
    );
    drop(window);
    let session = watchmaker::files::load_session(&file).unwrap();
    let generation_0 = session.regrow(0).unwrap();
    let record = generation_0.current();
    let uninterrupted = Search {
        settings: watchmaker::breeding::Settings {
            seed: search::run_seed(record.seed, 4),
            ..record.settings
        },
        plan: watchmaker::breeding::SearchPlan {
            population: 3,
            generations: 2,
            seconds: 6.0,
            ..Default::default()
        },
        from: Some(generation_0.robots()[4].genome.genotype()),
        threads: 2,
        effort: watchmaker::sim::solver::SolverEffort::Rule,
        prune: watchmaker::runs::search::Prune::Hopeless,
    };
    let finished = search::run(&uninterrupted, &Watch::default(), None, |_| {}).unwrap();
    let expected = finished.record(&uninterrupted, "gen 0 robot 5 automated");
    let watchmaker::breeding::Origin::Searched {
        robot: Some(4), run, ..
    } = &session.nodes[session.current].origin
    else {
        panic!("the current generation is not the run's");
    };
    assert_eq!(*run, expected, "the generation an uninterrupted run makes");
}

/// The ground of a terrace or the rough field, beige, not the grey plane nor an orange hinge.
fn beige([r, g, b]: [i32; 3]) -> bool {
    r > 110 && (16..70).contains(&(r - b)) && g - b > 5
}

/// The push arena's red ball.
fn ball_red([r, g, b]: [i32; 3]) -> bool {
    r > 150 && g < 90 && b < 100
}

/// Where the Settings rows are once the side panel is scrolled to its foot: the header
/// (when closed), the controller's box (grey, 60, on the panel's 27, when open) and the
/// task's row of buttons, flat, steps, rough and push.
const SETTINGS_HEADER: (u32, u32) = (1010, 689);
const CONTROLLER_BOX: (u32, u32) = (1120, 479);
const TASK_ROW_Y: u32 = 500;
const STEPS_X: u32 = 1140;
const PUSH_X: u32 = 1236;

impl Window {
    /// The side panel scrolled down as far as it goes, and still (egui scrolls smoothly);
    /// the pointer is left on the empty ground, where a click that egui places at its last
    /// position (its frames are slow under load) does no harm.
    fn to_panel_foot(&self, id: &str) {
        self.xdotool(&["mousemove", "--window", id, "1100", "300"]);
        std::thread::sleep(Duration::from_millis(500));
        for _ in 0..40 {
            self.xdotool(&["click", "5"]);
            std::thread::sleep(Duration::from_millis(100));
        }
        self.xdotool(&["mousemove", "--window", id, "60", "450"]);
        std::thread::sleep(Duration::from_secs(3));
    }

    /// The task's row at the panel's foot, if Settings is open: its pixels, whose
    /// highlighted button says which task is chosen.
    fn task_row(&mut self, id: &str, dir: &Path) -> Option<Vec<[u8; 3]>> {
        self.to_panel_foot(id);
        let (w, _, rgb) = pixels(&dir.join(self.screenshot(id)?));
        let (x, y) = CONTROLLER_BOX;
        let open = rgb[(y * w + x) as usize][0] > 45;
        let y = TASK_ROW_Y;
        let row = (y - 7..y + 7).flat_map(|py| (1085..1265).map(move |px| (py * w + px) as usize));
        open.then(|| row.map(|i| rgb[i]).collect())
    }

    /// Opens Settings and clicks the task's button at `x` until the row shows another
    /// task chosen; then clicks the empty ground, so egui lets the keys through to the
    /// window again.
    fn choose_task(&mut self, id: &str, dir: &Path, x: u32) {
        for _ in 0..8 {
            let Some(before) = self.task_row(id, dir) else {
                self.click(id, SETTINGS_HEADER.0, SETTINGS_HEADER.1);
                continue;
            };
            self.click(id, x, TASK_ROW_Y);
            if self.task_row(id, dir).is_some_and(|after| after != before) {
                self.click(id, 60, 450);
                return;
            }
        }
        panic!("the task was never chosen: {:?}", self.seen);
    }

    /// The scene's pixels that pass `test`, a few seconds on (a new generation's arenas are
    /// drawn by then).
    fn scene_count(&mut self, id: &str, dir: &Path, test: impl Fn([i32; 3]) -> bool) -> usize {
        std::thread::sleep(Duration::from_secs(8));
        let shot = self.screenshot(id).expect("a screenshot");
        let (w, _, rgb) = pixels(&dir.join(shot));
        count_in_scene(w, &rgb, test)
    }
}

#[test]
fn steps_and_push_chosen_in_settings_drop_new_random_robots_on_their_arenas_and_trials_rank_them() {
    if !display_available() {
        return;
    }
    let _turn = ONE_WINDOW_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = Scratch::new("gui-tasks");
    let mut window = Window::open(dir.path());
    let id = window.rendering();
    let flat = window.scene_count(&id, dir.path(), beige);
    window.choose_task(&id, dir.path(), STEPS_X);
    window.press(&id, "r", "new random generation 0 from seed 2");
    let terraces = window.scene_count(&id, dir.path(), beige);
    let no_balls = window.scene_count(&id, dir.path(), ball_red);
    assert!(
        flat < 5_000 && terraces > 100_000,
        "beige pixels on flat ground {flat}, on steps {terraces}"
    );
    window.press(&id, "t", "trial of 30 s");
    assert!(
        window.wait_for("went farthest", Duration::from_secs(240)),
        "no ranking: {:?}",
        window.seen
    );
    assert!(!window.seen.iter().any(|l| l.contains("pushed its ball")));
    window.choose_task(&id, dir.path(), PUSH_X);
    window.press(&id, "r", "new random generation 0 from seed 3");
    // Nine balls a few pixels across each (seed 3's largest robot spreads the pads wide),
    // where steps had none.
    let balls = window.scene_count(&id, dir.path(), ball_red);
    assert!(
        no_balls < 5 && balls > 20,
        "red ball pixels on steps {no_balls}, on push {balls}"
    );
    window.press(&id, "t", "trial of 30 s");
    assert!(
        window.wait_for("pushed its ball farthest", Duration::from_secs(240)),
        "no ranking by the ball: {:?}",
        window.seen
    );
}

/// Learn a gait (W) for robot 1 of seed 1 (19 actuated hinges) with a plan of one
/// generation: the window goes on meanwhile, then generation 1 is the same nine with robot 1
/// on its learned gait, the status saying before -> after, and the autosaved session holding
/// it (the card's picture is docs/learned-gait.png).
#[test]
fn learn_a_gait_makes_the_same_nine_with_the_robot_on_its_gait() {
    if !display_available() {
        return;
    }
    let _turn = ONE_WINDOW_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = Scratch::new("gui-learn");
    let plan = [
        "--seed",
        "1",
        "--learn-tries",
        "15",
        "--learn-seconds",
        "8",
        "--learn-drops",
        "1",
    ];
    let mut window = Window::launch(dir.path(), &plan);
    let id = window.rendering();
    window.press(&id, "1", "selected robot 1");
    window.press(&id, "w", "learning a gait for robot 1: 15 tries");
    assert!(
        window.wait_for("robot 1 with its learned gait", Duration::from_secs(900)),
        "the learning never ended: {:?}",
        window.seen
    );
    assert!(
        window
            .seen
            .iter()
            .any(|l| l.contains(" m, 15 tries of 8 s on 1 drop)"))
    );
    window.titled(&id, "Watchmaker - generation 1 (seed 1)");
    if let Some(picture) = window.screenshot(&id) {
        let _ = std::fs::copy(
            dir.path().join(picture),
            std::env::temp_dir().join("watchmaker-learned-gait.png"),
        );
    }
    let held = wait_until(Duration::from_secs(120), || {
        session_files(dir.path())
            .first()
            .and_then(|f| watchmaker::files::load_session(f).ok())
            .is_some_and(|s| s.nodes.len() >= 2)
    });
    assert!(held, "the learned generation was never saved");
    let _ = window.app.kill();
    let _ = window.app.wait();
    let file = session_files(dir.path()).remove(0);
    let session = watchmaker::files::load_session(&file).unwrap();
    let node = &session.nodes[session.current];
    let watchmaker::breeding::Origin::Learned {
        robot: 0, learning, ..
    } = &node.origin
    else {
        panic!("the current generation is not the learning's: {:?}", node.origin);
    };
    assert_eq!((node.generation, learning.evaluations), (1, 15));
    let regrown = session.regrow(session.current).unwrap();
    let before = session.regrow(0).unwrap();
    assert_eq!(regrown.robots()[0].gait.as_ref(), Some(&learning.gait));
    for (a, b) in regrown.robots().iter().zip(before.robots()) {
        assert_eq!(a.genome, b.genome, "the same nine");
    }
    assert!(
        regrown
            .robots()
            .iter()
            .enumerate()
            .all(|(k, r)| (k == 0) == r.gait.is_some())
    );
}

/// The autosaved session files in `dir`'s session folder.
fn session_files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(dir.join("saved_genomes/sessions"))
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    files
}

/// Waits up to two minutes (two windows on llvmpipe draw a frame every few seconds) for the
/// session file `file` to hold `nodes` generations.
fn wait_for_nodes(file: &Path, nodes: usize) {
    let held = wait_until(Duration::from_secs(120), || {
        watchmaker::files::load_session(file).map_or(0, |s| s.nodes.len()) >= nodes
    });
    assert!(held, "{} never held {nodes} generations", file.display());
}

/// Asks `done` every 50 ms until it says yes (true) or `timeout` has passed (false): for what
/// a window shows or writes a few frames later, and a frame can take seconds under llvmpipe.
fn wait_until(timeout: Duration, mut done: impl FnMut() -> bool) -> bool {
    let end = Instant::now() + timeout;
    while !done() {
        if Instant::now() >= end {
            return false;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    true
}

/// The generations of a session file, as (generation, parent) in file order.
fn tree(file: &Path) -> Vec<(u32, Option<usize>)> {
    let session = watchmaker::files::load_session(file).unwrap();
    session.nodes.iter().map(|n| (n.generation, n.parent())).collect()
}

/// One session in two windows: the second finds it locked and goes on in a copy, so each
/// window's generations end up whole in a file of its own; a window killed with SIGKILL leaves
/// no lock behind, and the next window opens the session and writes into it without a word.
#[test]
fn a_session_open_in_two_windows_keeps_both_windows_generations() {
    if !display_available() {
        return;
    }
    let _turn = ONE_WINDOW_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = Scratch::new("gui-two-windows");
    let mut first = Window::launch_on(0, dir.path(), &["--seed", "4"]);
    let first_id = first.rendering();
    first.press(&first_id, "9", "selected robot 9");
    first.press(&first_id, "e", "generation 1: nine mutants of robot 9");
    let files = session_files(dir.path());
    let [file] = files.as_slice() else {
        panic!("not one session file: {files:?}");
    };
    let file = file.clone();
    wait_for_nodes(&file, 2);
    let shown = file.display().to_string();
    let mut second = Window::launch_on(1, dir.path(), &["--session", shown.as_str()]);
    let second_id = second.rendering();
    assert!(
        second.wait_for("this window goes on in a copy, ", Duration::from_secs(30)),
        "the second window did not say the session is locked: {:?}",
        second.seen
    );
    let said = second
        .seen
        .iter()
        .find(|l| l.contains("goes on in a copy"))
        .unwrap()
        .clone();
    assert!(
        said.contains(&format!("is in use by process {}", first.app.id())),
        "{said}"
    );
    let copy = said
        .split_once("goes on in a copy, ")
        .and_then(|(_, rest)| rest.split_once(", whose"))
        .map(|(path, _)| std::path::PathBuf::from(path))
        .unwrap();
    assert_ne!(copy, file);
    // The steps that lost a branch: the second window goes back and breeds from robot 2,
    // then the first breeds from robot 1.
    second.press(&second_id, "ctrl+z", "generation 0 again");
    second.press(&second_id, "2", "selected robot 2");
    second.press(&second_id, "e", "generation 1: nine mutants of robot 2");
    wait_for_nodes(&copy, 3);
    first.press(&first_id, "1", "selected robot 1");
    first.press(&first_id, "e", "generation 2: nine mutants of robot 1");
    wait_for_nodes(&file, 3);
    let _ = first.app.kill();
    let _ = first.app.wait();
    drop(second);
    assert_eq!(
        tree(&file),
        [(0, None), (1, Some(0)), (2, Some(1))],
        "the first window's line: {:?}",
        first.seen
    );
    assert_eq!(
        tree(&copy),
        [(0, None), (1, Some(0)), (1, Some(0))],
        "the second window's branch beside the generations it copied"
    );
    for (path, wanted) in [(&file, "gen 2 · robot 1 of gen 1"), (&copy, "2 branches")] {
        let out = Command::new(env!("CARGO_BIN_EXE_watchmaker"))
            .arg("session")
            .arg(path)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success() && text.contains(wanted),
            "{}: {text}",
            path.display()
        );
    }
    // The first window was killed holding its lock; the next window takes it.
    let mut third = Window::launch_on(0, dir.path(), &["--session", shown.as_str()]);
    let third_id = third.rendering();
    third.press(&third_id, "3", "selected robot 3");
    third.press(&third_id, "e", "generation 3: nine mutants of robot 3");
    wait_for_nodes(&file, 4);
    assert!(
        !third
            .seen
            .iter()
            .any(|l| l.contains("in use by") || l.contains("goes on in a copy")),
        "{:?}",
        third.seen
    );
    drop(third);
    assert_eq!(tree(&file).len(), 4, "the third window wrote into the session");
    assert_eq!(session_files(dir.path()).len(), 2, "no other copy");
}

/// A learning killed (SIGKILL) with its window, after its first generation: the window
/// reopened on the session offers it, Shift+W resumes it, and it ends as a generation whose
/// robot carries the gait of all its tries, the learning's state then gone.
#[test]
fn a_learning_killed_with_its_window_resumes_when_the_session_is_reopened() {
    if !display_available() {
        return;
    }
    let _turn = ONE_WINDOW_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = Scratch::new("gui-learn-resume");
    // Robot 2 of seed 1 has 2 actuated hinges: generations of 8 tries, 3 of them.
    let plan = [
        "--learn-tries",
        "24",
        "--learn-seconds",
        "6",
        "--learn-drops",
        "1",
    ];
    let mut args = vec!["--seed", "1"];
    args.extend(plan);
    let mut window = Window::launch(dir.path(), &args);
    let id = window.rendering();
    window.press(&id, "2", "selected robot 2");
    window.press(&id, "w", "learning a gait for robot 2: 24 tries");
    let file = session_files(dir.path()).remove(0);
    let state = file.with_extension("learning").join("state.ron");
    let saved = wait_until(Duration::from_secs(600), || {
        std::fs::read_to_string(&state).is_ok_and(|s| s.contains("evaluations: 8,"))
    });
    assert!(saved, "no learning state after a generation");
    drop(window);
    let shown = file.display().to_string();
    let mut args = plan.to_vec();
    args.extend(["--session", shown.as_str()]);
    let mut window = Window::launch(dir.path(), &args);
    let id = window.rendering();
    assert!(
        window.wait_for("of 24 tries: Shift+W resumes it", Duration::from_secs(60)),
        "no offer: {:?}",
        window.seen
    );
    window.press(&id, "shift+w", "learning of robot 2 of gen 0, stopped after");
    assert!(
        window.wait_for("robot 2 with its learned gait", Duration::from_secs(900)),
        "the resumed learning never ended: {:?}",
        window.seen
    );
    window.titled(&id, "Watchmaker - generation 1 (seed 1)");
    wait_for_nodes(&file, 2);
    assert!(
        wait_until(Duration::from_secs(60), || !state.exists()),
        "the finished learning, saved, took its state away"
    );
    drop(window);
    let session = watchmaker::files::load_session(&file).unwrap();
    let watchmaker::breeding::Origin::Learned {
        robot: 1, learning, ..
    } = &session.nodes[session.current].origin
    else {
        panic!("the current generation is not the learning's");
    };
    assert_eq!(learning.evaluations, 24);
    let regrown = session.regrow(session.current).unwrap();
    assert_eq!(regrown.robots()[1].gait.as_ref(), Some(&learning.gait));
}
