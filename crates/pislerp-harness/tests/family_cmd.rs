//! `pislerp family`: a one-flight family runs and writes its summary; bad family files get one
//! line naming the file and what was expected.

mod common;

use common::{one_error_line, pislerp, repo};

fn family(dir: &std::path::Path, text: &str) -> std::path::PathBuf {
    let p = dir.join("f.toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn a_one_flight_family_scores_every_estimator() {
    let d = tempfile::tempdir().unwrap();
    let smoke = repo("configs/smoke.toml");
    let f = family(
        d.path(),
        &format!(
            "runs = 1\n[[estimators]]\nname = \"gyro-only\"\n[[flights]]\nconfig = {smoke:?}\nclass = \"t\"\nhalf = \"tuning\"\n"
        ),
    );
    let o = pislerp().arg("family").arg(&f).arg("--out").arg(d.path().join("o")).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("o/summary.json")).unwrap()).unwrap();
    let total = s["flights"][0]["estimators"]["gyro-only"]["rmse_deg"]["total"].as_f64().unwrap();
    assert!(total.is_finite() && total > 0.0);
    assert_eq!(s["groups"][0]["estimators"]["gyro-only"]["median_total_deg"].as_f64().unwrap(), total);
}

#[test]
fn bad_family_files_are_one_line() {
    let d = tempfile::tempdir().unwrap();
    for (text, expected) in [
        ("runs = 1\n[[flights]]\nconfig = \"a.toml\"\nclass = \"t\"\nhalf = \"half\"\n", "tuning"),
        ("runs = 0\n[[flights]]\nconfig = \"a.toml\"\nclass = \"t\"\nhalf = \"check\"\n", "runs"),
        ("runs = 1\n", "flights"),
        ("runs = 1\nflights = []\n", "[[flights]]"),
        (
            "[[estimators]]\nname = \"gyro-only\"\nlabel = \"../x\"\n[[flights]]\nconfig = \"a.toml\"\nclass = \"t\"\nhalf = \"check\"\n",
            "label",
        ),
        ("[[flights]]\nconfig = \"missing.toml\"\nclass = \"t\"\nhalf = \"check\"\n", "missing.toml"),
    ] {
        let f = family(d.path(), text);
        let o = pislerp().arg("family").arg(&f).output().unwrap();
        assert_eq!(o.status.code(), Some(1), "{text}");
        let line = one_error_line(&o);
        assert!(line.contains("f.toml") || line.contains("missing.toml"), "{line}");
        assert!(line.contains(expected), "{text}: {line}");
    }
}

#[test]
fn an_output_that_is_an_input_is_refused_and_the_inputs_stay() {
    let d = tempfile::tempdir().unwrap();
    let flight = d.path().join("flight.toml");
    std::fs::copy(repo("configs/smoke.toml"), &flight).unwrap();
    let f = family(
        d.path(),
        "runs = 1\n[[flights]]\nconfig = \"flight.toml\"\nclass = \"t\"\nhalf = \"check\"\n",
    );
    // An estimators file named summary.json: `--out` its directory would overwrite it.
    let estimators = d.path().join("summary.json");
    std::fs::write(&estimators, "[[estimators]]\nname = \"gyro-only\"\n").unwrap();
    let inputs = [&f, &flight, &estimators];
    let before: Vec<Vec<u8>> = inputs.iter().map(|p| std::fs::read(p).unwrap()).collect();
    for (out, expected) in [
        (f.clone(), "--out is the same file as FAMILY"),
        (flight.clone(), "--out is the same file as a flight's config"),
        (d.path().to_path_buf(), "--out's summary.json is the same file as --config"),
    ] {
        let o = pislerp()
            .arg("family")
            .arg(&f)
            .arg("--config")
            .arg(&estimators)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{}", out.display());
        let line = one_error_line(&o);
        assert!(line.contains(expected), "{}: {line}", out.display());
        let after: Vec<Vec<u8>> = inputs.iter().map(|p| std::fs::read(p).unwrap()).collect();
        assert_eq!(before, after, "{}", out.display());
    }
}
