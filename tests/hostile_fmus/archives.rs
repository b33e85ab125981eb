//! The crafted archives are what they say.

use super::*;

#[test]
fn the_crafted_archives_are_what_they_say() {
    // The writer's deflated zeros and CRCs, read back by the zip crate.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("zeros.zip");
    craft::write(
        &path,
        &[Entry::zeros("z", 1000), Entry::stored("a", b"abc")],
    );
    let mut z = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
    let mut bytes = vec![];
    std::io::Read::read_to_end(&mut z.by_name("z").unwrap(), &mut bytes).unwrap();
    assert_eq!(bytes.len(), 258_001);
    assert!(bytes.iter().all(|&b| b == 0));
    assert_eq!(craft::crc32_of_zeros(258_001), craft::crc32(&bytes));
    assert_eq!(craft::crc32(b"abc"), 0x3524_41C2);
}

#[test]
fn a_zip_bomb_is_refused_before_anything_is_unpacked() {
    let sb = Sandbox::new();
    // 2.17 GB of zeros in 13.6 MB; index and data tell the truth.
    let zeros = Entry::zeros("resources/zeros.bin", 8_400_000);
    let total = zeros.size
        + craft::entries_of(&tank())
            .iter()
            .map(|e| e.size)
            .sum::<u64>();
    let bomb = tank_archive(&sb, "bomb.fmu", vec![zeros]);
    assert!(std::fs::metadata(&bomb).unwrap().len() < 20_000_000);
    every_command_refuses(
        &sb,
        &bomb,
        &format!("the archive's index says it unpacks to {total} bytes, more than the limit of 1 GiB (1073741824 bytes) an FMU may unpack to"),
    );
}

#[test]
fn an_entry_that_holds_more_than_its_index_says_is_refused() {
    let sb = Sandbox::new();
    // 26 MB of zeros declared as 1000 bytes.
    let mut liar = Entry::zeros("resources/table.bin", 100_000);
    liar.size = 1000;
    let fmu = tank_archive(&sb, "liar.fmu", vec![liar]);
    every_command_refuses(
        &sb,
        &fmu,
        "entry `resources/table.bin` holds more than the 1000 bytes the archive's index declares for it",
    );
}

#[test]
fn a_flood_of_entries_is_refused() {
    let sb = Sandbox::new();
    let path = sb.path("flood.fmu");
    {
        let mut z = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored);
        for i in 0..65_536 {
            z.start_file(format!("resources/{i}"), options).unwrap();
        }
        z.finish().unwrap();
    }
    every_command_refuses(
        &sb,
        &path,
        "the archive has 65536 entries, more than the limit of 65535 on an FMU",
    );
}

#[test]
fn entries_that_leave_the_folder_are_refused() {
    let sb = Sandbox::new();
    let outside = sb.path("abs.txt");
    let cases = [
        (
            Entry::stored("../escape.txt", b"x"),
            "entry `../escape.txt` would be written outside the folder the FMU is unpacked into",
        ),
        (
            Entry::stored("resources/../../escape.txt", b"x"),
            "entry `resources/../../escape.txt` would be written outside",
        ),
        (
            Entry::stored(s(&outside), b"x"),
            "would be written outside the folder the FMU is unpacked into (an absolute path, or `..`)",
        ),
        (
            Entry::symlink("resources/passwd", "/etc/passwd"),
            "entry `resources/passwd` is a symbolic link; gdmi does not unpack links out of an FMU",
        ),
        (
            Entry::symlink("resources/up", "../.."),
            "entry `resources/up` is a symbolic link",
        ),
    ];
    for (i, (entry, want)) in cases.into_iter().enumerate() {
        let fmu = tank_archive(&sb, &format!("escape{i}.fmu"), vec![entry]);
        every_command_refuses(&sb, &fmu, want);
        for gone in [
            sb.path("escape.txt"),
            outside.clone(),
            sb.dir.path().join("../escape.txt"),
        ] {
            assert!(!gone.exists(), "{}", gone.display());
        }
    }
}

#[test]
fn an_fmu_file_over_the_limit_is_refused_unread() {
    let sb = Sandbox::new();
    // Sparse: costs nothing on disk.
    let big = sb.path("big.fmu");
    std::fs::File::create(&big)
        .unwrap()
        .set_len((1 << 30) + 1)
        .unwrap();
    refused(
        &sb,
        &["fmu", "info", s(&big)],
        "the file has 1073741825 bytes, more than the limit of 1 GiB (1073741824 bytes) on an FMU",
        &[],
    );
}

// ---------------------------------------------------------------------------------
// Leftovers: crashes, kills, and the sweep of what they left.

/// What is in TMPDIR now: unpacked FMUs (a regular `modelDescription.xml`) and folders
/// that link to one.
pub(crate) fn unpacks(sb: &Sandbox) -> (usize, usize) {
    let mut real = 0;
    let mut linked = 0;
    for p in sb.left() {
        if p.file_name().is_some_and(|n| n == "modelDescription.xml") {
            match std::fs::symlink_metadata(&p) {
                Ok(m) if m.file_type().is_symlink() => linked += 1,
                Ok(_) => real += 1,
                Err(_) => {}
            }
        }
    }
    (real, linked)
}

/// Waits (a minute at most) until `ready` holds.
pub(crate) fn wait_for(what: &str, mut ready: impl FnMut() -> bool) {
    let end = Instant::now() + Duration::from_secs(60);
    while !ready() {
        assert!(Instant::now() < end, "waited a minute for {what}");
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// The decay-rate spec of the quirky FMU at `fmu`, evaluated on 20 goals.
pub(crate) fn decay_spec(sb: &Sandbox, fmu: &Path) -> PathBuf {
    let spec = sb.path("decay.yaml");
    std::fs::write(
        &spec,
        format!(
            "plant:\n  kind: fmu\n  path: {}\n  timeout: 1\n  reset: fresh\nactions:\n  - {{name: k, range: [0.1, 3]}}\ngoal:\n  - {{name: x, range: [0, 1], tolerance: 0.0001}}\nsolver: {{method: dls, max_calls: 30, seed: 2}}\nevaluation: {{goals: 20, sample: {{kind: box}}}}\n",
            fmu.display()
        ),
    )
    .unwrap();
    spec
}
