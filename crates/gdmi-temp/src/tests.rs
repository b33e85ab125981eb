use super::*;

/// The id of a process that has exited and been reaped.
fn dead_pid() -> u32 {
    let mut child = std::process::Command::new("true").spawn().unwrap();
    let pid = child.id();
    child.wait().unwrap();
    assert!(!alive(pid));
    pid
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_folder_is_named_for_its_owner_locked_and_removed_when_dropped() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = Dir::new_in(tmp.path(), "fmu").unwrap();
    let name = dir
        .path()
        .file_name()
        .unwrap()
        .to_str()
        .unwrap()
        .to_string();
    assert!(
        name.starts_with(&format!("gdmi-fmu-{}-", std::process::id())),
        "{name}"
    );
    assert_eq!(dir_owner(&name), Some(std::process::id()));
    assert!(
        Lock::try_path(dir.path()).unwrap().is_none(),
        "held while it lives"
    );
    // Our own folder is never stale, however it looks.
    assert_eq!(sweep(tmp.path()), 0);
    assert!(dir.path().is_dir());
    let path = dir.path().to_path_buf();
    drop(dir);
    assert!(!path.exists());
}

#[test]
fn names_of_other_kinds_have_no_owner() {
    for name in [
        "gdmi-fmu123456",
        "gdmi-fmuAbc",
        "gdmi-fmu-12a-xyz",
        "gdmi--12-xyz",
        "gdmi-FMU-12-xyz",
        "gdmi-fmu-12-",
        "gdmi-fmu-12-x.y",
        "other-fmu-12-xyz",
        "gdmi-fmu-99999999999999999999-xyz",
    ] {
        assert_eq!(dir_owner(name), None, "{name}");
    }
    assert_eq!(dir_owner("gdmi-worker-42-Ab3dE"), Some(42));
}

#[test]
fn the_sweep_removes_only_folders_whose_owner_is_gone() {
    let tmp = tempfile::tempdir().unwrap();
    let dead = dead_pid();
    let live = std::process::Command::new("sleep")
        .arg("30")
        .spawn()
        .unwrap();
    let make = |name: &str| {
        let p = tmp.path().join(name);
        std::fs::create_dir(&p).unwrap();
        std::fs::write(p.join("modelDescription.xml"), "x").unwrap();
        p
    };
    let stale = make(&format!("gdmi-fmu-{dead}-aB3xYz"));
    let nested = stale.join("binaries/linux64");
    std::fs::create_dir_all(&nested).unwrap();
    std::fs::write(nested.join("m.so"), "x").unwrap();
    let of_a_live_process = make(&format!("gdmi-worker-{}-aB3xYz", live.id()));
    // Dead by its id, but locked: a live run in another PID namespace.
    let locked = make(&format!("gdmi-fmu-{dead}-Locked"));
    let _held = Lock::try_path(&locked).unwrap().unwrap();
    let old_naming = make("gdmi-fmuQ1w2E3");
    let another = make(&format!("fmpy-{dead}-aB3xYz"));
    // A link of the naming, to a folder elsewhere: never followed.
    let elsewhere = tempfile::tempdir().unwrap();
    std::fs::write(elsewhere.path().join("keep"), "x").unwrap();
    std::os::unix::fs::symlink(
        elsewhere.path(),
        tmp.path().join(format!("gdmi-fmu-{dead}-Linked")),
    )
    .unwrap();
    assert_eq!(sweep(tmp.path()), 1);
    assert!(!stale.exists());
    for kept in [&of_a_live_process, &locked, &old_naming, &another] {
        assert!(kept.join("modelDescription.xml").exists(), "{kept:?}");
    }
    assert!(elsewhere.path().join("keep").exists());
    assert_eq!(names(tmp.path()).len(), 5);
    let mut live = live;
    live.kill().unwrap();
    live.wait().unwrap();
}

#[test]
fn a_temporary_file_becomes_its_target_or_goes() {
    let tmp = tempfile::tempdir().unwrap();
    let target = tmp.path().join("out.csv");
    let mut f = TempFile::beside(&target).unwrap();
    assert_eq!(
        f.path().file_name().unwrap().to_str().unwrap(),
        format!(".out.csv.{}.tmp", std::process::id())
    );
    assert!(
        Lock::try_path(f.path()).unwrap().is_none(),
        "locked while open"
    );
    f.write_all(b"one").unwrap();
    f.persist(&target).unwrap();
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "one");
    assert_eq!(names(tmp.path()), ["out.csv"]);
    let mut f = TempFile::beside(&target).unwrap();
    f.write_all(b"two").unwrap();
    drop(f);
    assert_eq!(names(tmp.path()), ["out.csv"], "dropped before persist");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "one");
}

#[test]
fn stale_temporary_files_beside_a_target_are_swept_and_no_others() {
    let tmp = tempfile::tempdir().unwrap();
    let target = tmp.path().join("out.csv");
    let dead = dead_pid();
    let mut live = std::process::Command::new("sleep")
        .arg("30")
        .spawn()
        .unwrap();
    let write = |name: String| {
        std::fs::write(tmp.path().join(&name), "x").unwrap();
        name
    };
    let stale = write(format!(".out.csv.{dead}.tmp"));
    let locked = write(format!(".out.csv.{}.tmp", dead_pid()));
    let _held = Lock::try_path(&tmp.path().join(&locked)).unwrap().unwrap();
    let kept = [
        write(format!(".out.csv.{}.tmp", live.id())),
        locked.clone(),
        write(format!(".other.csv.{dead}.tmp")),
        write(format!(".out.csv.5.{dead}.tmp")),
        write(format!(".out.csv.{dead}x.tmp")),
        write(format!("out.csv.{dead}.tmp")),
    ];
    assert_eq!(sweep_beside(&target), 1);
    assert!(!tmp.path().join(&stale).exists());
    for k in &kept {
        assert!(tmp.path().join(k).exists(), "{k}");
    }
    // Making a temporary file sweeps first.
    let again = write(format!(".out.csv.{dead}.tmp"));
    let f = TempFile::beside(&target).unwrap();
    assert!(!tmp.path().join(again).exists());
    drop(f);
    live.kill().unwrap();
    live.wait().unwrap();
}

#[test]
fn no_process_has_an_impossible_id_and_ours_is_alive() {
    assert!(alive(std::process::id()));
    assert!(alive(0), "never swept");
    assert!(alive(u32::MAX), "never swept");
}
