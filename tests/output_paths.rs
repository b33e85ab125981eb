//! Output paths are checked before any work: an output that is an input is refused (the
//! input is left as it was), as is a folder, a missing folder, or two outputs that are
//! one file; special files are written in place, not replaced by a regular file.

mod common;

use common::{gdmi, stderr};
use std::path::Path;

fn copy_spec(dir: &Path) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let spec = dir.join("linear.yaml");
    std::fs::copy(root.join("specs/linear.yaml"), &spec).unwrap();
    spec.display().to_string()
}

/// Runs `args`, expecting exit 2 with `says` in the first line of stderr and `spec`
/// unchanged.
fn refused(args: &[&str], spec: &str, says: &str) {
    let before = std::fs::read(spec).unwrap();
    let out = gdmi(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
    let first = stderr(&out).lines().next().unwrap_or_default().to_string();
    assert!(first.contains(says), "{args:?}: {first}");
    assert_eq!(
        std::fs::read(spec).unwrap(),
        before,
        "{args:?} changed the spec"
    );
}

#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_kept() {
    let dir = tempfile::tempdir().unwrap();
    let spec = copy_spec(dir.path());
    let is_spec = "is the spec this command reads";
    refused(
        &["solve", &spec, "--trace", &spec],
        &spec,
        &format!("--trace {spec}: {is_spec}"),
    );
    refused(
        &["train", &spec, "--calls", "10", "--out", &spec],
        &spec,
        &format!("--out {spec}: {is_spec}"),
    );
    refused(&["compare", &spec, "--csv", &spec], &spec, "--csv");
    // The same file by another name.
    let other = format!("{}/./linear.yaml", dir.path().display());
    refused(&["solve", &spec, "--plot", &other], &spec, is_spec);
    // A model read and written at once.
    let model = dir.path().join("m.json").display().to_string();
    let out = gdmi(&["train", &spec, "--calls", "200", "--out", &model]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let before = std::fs::read(&model).unwrap();
    refused(
        &["solve", &spec, "--model", &model, "--trace", &model],
        &spec,
        "is the file this command reads",
    );
    assert_eq!(std::fs::read(&model).unwrap(), before);
}

#[test]
fn bad_output_paths_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let spec = copy_spec(dir.path());
    let trace = dir.path().join("t.csv");
    std::fs::write(&trace, "an earlier trace").unwrap();
    let t = trace.display().to_string();
    let folder = dir.path().display().to_string();
    refused(&["solve", &spec, "--trace", &folder], &spec, "is a folder");
    // A bad --plot after a good --trace: nothing runs, the old trace stays.
    refused(
        &[
            "solve",
            &spec,
            "--trace",
            &t,
            "--plot",
            "/no/such/folder/p.svg",
        ],
        &spec,
        "the folder /no/such/folder does not exist",
    );
    assert_eq!(std::fs::read_to_string(&trace).unwrap(), "an earlier trace");
    refused(
        &["solve", &spec, "--trace", &t, "--plot", &t],
        &spec,
        "is also the --trace file",
    );
    assert_eq!(std::fs::read_to_string(&trace).unwrap(), "an earlier trace");
}

#[test]
fn special_files_are_written_in_place() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let spec = copy_spec(dir.path());
    let out = gdmi(&["solve", &spec, "--trace", "/dev/null"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(std::fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
    // A FIFO, read as gdmi writes it.
    let fifo = dir.path().join("fifo");
    let c = std::ffi::CString::new(fifo.as_os_str().as_encoded_bytes()).unwrap();
    // SAFETY: creates a FIFO at a path of our own temporary folder.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let out = gdmi(&["solve", &spec, "--trace", fifo.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = reader.join().unwrap();
    assert!(text.starts_with("call,kind,error,"), "{text}");
    assert!(
        std::fs::metadata(&fifo).unwrap().file_type().is_fifo(),
        "still a FIFO"
    );
}
