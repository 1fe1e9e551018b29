//! The `caustic` executable: renders files, reports figures, fails with one-line errors.

use std::process::Command;

fn caustic() -> Command {
    Command::new(env!("CARGO_BIN_EXE_caustic"))
}

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

#[test]
fn render_writes_png_and_exr_and_prints_figures() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["out.png", "out.exr"] {
        let out = dir.path().join(name);
        let res = caustic()
            .args(["render", &format!("{ROOT}/scenes/default.toml"), "-o"])
            .arg(&out)
            .args([
                "--width",
                "64",
                "--height",
                "48",
                "--spp",
                "1",
                "--threads",
                "2",
                "--seed",
                "3",
            ])
            .output()
            .unwrap();
        assert!(res.status.success(), "{}", String::from_utf8_lossy(&res.stderr));
        let stdout = String::from_utf8_lossy(&res.stdout);
        assert!(stdout.contains("64x48") && stdout.contains("Mrays/s"), "{stdout}");
        let img = image::open(&out).unwrap();
        assert_eq!((img.width(), img.height()), (64, 48));
    }
}

#[test]
fn bad_input_exits_non_zero_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    for args in [
        vec![
            "render".to_string(),
            format!("{ROOT}/tests/bad_input/negative_radius.toml"),
            "-o".into(),
        ],
        vec!["render".to_string(), format!("{ROOT}/no/such/scene.toml"), "-o".into()],
        vec![
            "render".to_string(),
            format!("{ROOT}/scenes/default.toml"),
            "--integrator".into(),
            "magic".into(),
            "-o".into(),
        ],
    ] {
        let res = caustic().args(&args).arg(&out).output().unwrap();
        assert!(!res.status.success());
        let err = String::from_utf8_lossy(&res.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.starts_with("caustic: "), "{err}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(!out.exists());
    }
}

#[test]
fn unwritable_output_is_a_clean_error() {
    let res = caustic()
        .args([
            "render",
            &format!("{ROOT}/scenes/default.toml"),
            "--width",
            "8",
            "--height",
            "8",
            "-o",
            "/no/such/dir/x.png",
        ])
        .output()
        .unwrap();
    assert!(!res.status.success());
    let err = String::from_utf8_lossy(&res.stderr);
    assert!(err.contains("cannot write"), "{err}");
}

#[test]
fn a_closed_stdout_is_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let mut child = caustic()
        .args([
            "render",
            &format!("{ROOT}/scenes/cornell.toml"),
            "--spp",
            "1",
            "--width",
            "16",
            "--height",
            "16",
            "-o",
        ])
        .arg(dir.path().join("x.png"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.status.success());
}

#[test]
fn stress_soak_prints_its_counts() {
    let res = caustic().args(["bench", "stress", "--minutes", "0.001"]).output().unwrap();
    let stdout = String::from_utf8_lossy(&res.stdout);
    assert!(res.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&res.stderr));
    for what in
        ["random scenes:", "self-intersection, sphere", "self-intersection, triangle", "leaks"]
    {
        assert!(stdout.contains(what), "{what} missing from\n{stdout}");
    }
    assert!(stdout.contains(", 0 self-hits"), "{stdout}");
    assert!(stdout.contains(", 0 leaks"), "{stdout}");
}

/// `--noise` stops the render at its target, before the sample budget, and the last line
/// says the estimate it stopped at and the seconds.
#[test]
fn noise_target_stops_and_reports() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.exr");
    let res = caustic()
        .args(["render", &format!("{ROOT}/scenes/box_glass_mirror.toml"), "-o"])
        .arg(&out)
        .args(["--width", "32", "--height", "24", "--integrator", "path", "--threads", "2"])
        .args(["--noise", "0.05", "--spp", "4096"])
        .output()
        .unwrap();
    assert!(res.status.success(), "{}", String::from_utf8_lossy(&res.stderr));
    let text = String::from_utf8_lossy(&res.stdout);
    let line = text.lines().last().unwrap();
    let figure = line
        .strip_prefix("noise estimate: relMSE ")
        .and_then(|r| r.split_whitespace().next())
        .and_then(|x| x.parse::<f64>().ok())
        .unwrap_or_else(|| panic!("last line: {line}"));
    assert!(figure <= 0.05 * 0.05, "{line}");
    assert!(line.ends_with(" s"), "{line}");
    let spp: u32 =
        text.split(" spp").next().and_then(|h| h.rsplit(' ').next()).unwrap().parse().unwrap();
    assert!(spp < 4096, "{text}");
}

#[test]
fn bad_noise_and_adaptive_flags_name_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    for (flag, value) in
        [("--noise", "-0.1"), ("--noise", "NaN"), ("--noise", "2"), ("--adaptive", "maybe")]
    {
        let res = caustic()
            .args(["render", &format!("{ROOT}/scenes/default.toml"), "-o"])
            .arg(&out)
            .args([flag, value])
            .output()
            .unwrap();
        assert!(!res.status.success());
        let err = String::from_utf8_lossy(&res.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(flag) && !err.contains("panicked"), "{err}");
        assert!(!out.exists());
    }
}
