//! Genome files on disk: atomic writes that never overwrite, and reads that refuse what is
//! not a genome before parsing it.

use crate::Scratch;
use std::fs;
use watchmaker::storage::{MAX_FILE_BYTES, load, write_new, write_replacing};

#[test]
fn write_new_never_overwrites_and_leaves_no_temporary_files() {
    let dir = Scratch::new("write");
    let path = dir.path().join("g.ron");
    let first = write_new(&path, b"one").unwrap();
    let second = write_new(&path, b"two").unwrap();
    let third = write_new(&path, b"three").unwrap();
    assert_eq!(first, path);
    assert_eq!(second, dir.path().join("g-1.ron"));
    assert_eq!(third, dir.path().join("g-2.ron"));
    assert_eq!(fs::read(&path).unwrap(), b"one");
    assert_eq!(fs::read(&second).unwrap(), b"two");
    let names: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 3, "{names:?}");
    let missing = write_new(&dir.path().join("nope/g.ron"), b"x").unwrap_err();
    assert!(
        missing.problem.to_string().contains("does not exist"),
        "{missing}"
    );
}

#[test]
fn an_oversized_or_missing_file_is_refused_before_parsing() {
    let dir = Scratch::new("load");
    let big = dir.path().join("big.ron");
    fs::write(&big, vec![b' '; (MAX_FILE_BYTES + 10) as usize]).unwrap();
    assert!(
        load(&big)
            .unwrap_err()
            .problem
            .to_string()
            .contains("larger than")
    );
    assert!(
        load(&dir.path().join("none.ron"))
            .unwrap_err()
            .problem
            .to_string()
            .contains("no such file")
    );
    assert!(
        load(dir.path())
            .unwrap_err()
            .problem
            .to_string()
            .contains("folder")
    );
    let binary = dir.path().join("bin.ron");
    fs::write(&binary, [0xff, 0xfe, 0x00]).unwrap();
    assert!(load(&binary).unwrap_err().problem.to_string().contains("UTF-8"));
}

#[test]
fn write_replacing_swaps_the_whole_file_or_leaves_the_old_one() {
    let dir = Scratch::new("replace");
    let path = dir.path().join("session.ron");
    write_replacing(&path, b"first version").unwrap();
    write_replacing(&path, b"second").unwrap();
    assert_eq!(fs::read(&path).unwrap(), b"second");
    let names: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["session.ron"], "no temporary file is left");
    // A replacement that cannot land (a folder stands in the way) changes nothing.
    let blocked = dir.path().join("blocked.ron");
    fs::create_dir(&blocked).unwrap();
    fs::write(blocked.join("inside"), b"x").unwrap();
    assert!(write_replacing(&blocked, b"new").is_err());
    assert!(blocked.join("inside").is_file());
    assert!(write_replacing(&dir.path().join("nope/s.ron"), b"x").is_err());
    assert_eq!(
        fs::read_dir(dir.path()).unwrap().count(),
        2,
        "nothing left behind"
    );
}
