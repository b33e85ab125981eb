use super::*;
use crate::archive::binary_entry;
use std::io::Read;

fn entries(path: &Path) -> Vec<String> {
    let mut z = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let mut names: Vec<String> = (0..z.len())
        .map(|i| z.by_index(i).unwrap().name().to_string())
        .collect();
    names.sort();
    let mut xml = String::new();
    z.by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut xml)
        .unwrap();
    assert!(xml.starts_with("<?xml"));
    names
}

#[test]
fn the_fmus_have_the_layout_of_the_standard() {
    let paths = packed_for_tests().unwrap();
    assert_eq!(paths.len(), 2);
    #[cfg(all(target_os = "linux", target_arch = "x86_64"))]
    {
        assert_eq!(
            entries(&paths[0]),
            ["binaries/linux64/three_tank.so", "modelDescription.xml"]
        );
        assert_eq!(
            entries(&paths[1]),
            [
                "binaries/x86_64-linux/dc_motor.so",
                "modelDescription.xml",
                "resources/load_profile.csv"
            ]
        );
    }
    assert_eq!(platform_folder(2).is_ok(), platform_folder(3).is_ok());
}

/// An archive's entries (sorted) with their bytes.
fn contents(path: &Path) -> Vec<(String, Vec<u8>)> {
    let mut z = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let mut entries: Vec<(String, Vec<u8>)> = (0..z.len())
        .map(|i| {
            let mut f = z.by_index(i).unwrap();
            let mut bytes = Vec::new();
            f.read_to_end(&mut bytes).unwrap();
            (f.name().to_string(), bytes)
        })
        .collect();
    entries.sort();
    entries
}

#[test]
fn the_quirky_fmus_are_one_binary_in_seven_archives() {
    let q = quirky_for_tests().unwrap();
    let dir = workspace_root()
        .join("target")
        .join("test-fmus")
        .join("quirky");
    let so = |v| binary_entry(v, "quirky").unwrap();
    let md = "modelDescription.xml".to_string();
    let txt = "resources/quirks.txt".to_string();
    let names = |p: &Path| -> Vec<String> { contents(p).into_iter().map(|e| e.0).collect() };
    let file = |p: &Path, name: &str| -> Vec<u8> {
        let entries = contents(p);
        entries.into_iter().find(|e| e.0 == name).unwrap().1
    };
    let mut plain = vec![so(2), md.clone()];
    plain.sort();
    let mut quirky = vec![so(2), md.clone(), txt.clone()];
    quirky.sort();
    for p in [&q.clean, &q.once_per_process, &q.vendor] {
        assert_eq!(names(p), plain, "{}", p.display());
    }
    for (p, quirk) in [
        (&q.discard_before_setup, "discard_before_setup\n"),
        (&q.lying_reset, "lying_reset\n"),
        (&q.prints_stdout, "prints_stdout\n"),
    ] {
        assert_eq!(names(p), quirky, "{}", p.display());
        assert_eq!(file(p, &txt), quirk.as_bytes());
    }
    let mut fmi3 = vec![so(3), md.clone()];
    fmi3.sort();
    assert_eq!(names(&q.missing_function), fmi3);
    #[cfg(all(target_os = "linux", target_arch = "x86_64"))]
    assert_eq!(so(3), "binaries/x86_64-linux/quirky.so");
    let binary = file(&q.clean, &so(2));
    assert_eq!(file(&q.missing_function, &so(3)), binary);
    for p in [&q.vendor, &q.lying_reset] {
        assert_eq!(file(p, &so(2)), binary);
    }
    for p in [
        &q.clean,
        &q.discard_before_setup,
        &q.lying_reset,
        &q.prints_stdout,
        &q.once_per_process,
        &q.missing_function,
        &q.vendor,
    ] {
        assert_eq!(p.parent(), Some(dir.as_path()));
        assert!(
            names(p).iter().all(|n| !n.ends_with('/')),
            "no folder entries"
        );
    }

    let text = |p: &Path| String::from_utf8(file(p, &md)).unwrap();
    assert!(!text(&q.clean).contains("canBeInstantiatedOnlyOncePerProcess"));
    assert!(text(&q.once_per_process).contains("canBeInstantiatedOnlyOncePerProcess=\"true\""));
    let v3 = text(&q.missing_function);
    assert!(v3.contains("fmiVersion=\"3.0\"") && v3.contains("instantiationToken="));
    let vendor = file(&q.vendor, &md);
    assert!(std::str::from_utf8(&vendor).is_err(), "ISO-8859-1 bytes");
    assert!(vendor.starts_with(b"<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>"));
    assert!(vendor.contains(&0xB0));
}
