//! The defaults written in the estimator parameters' doc comments are the code's: each field doc's
//! `(default ...)` in `pislerp-estimator`'s parameter files, read from the source, is compared
//! with the field of the type's `Default`, serialized to TOML (the same serde derives the
//! `[[estimators]]` entries are read with). A default changed in one place only fails here.

use std::path::Path;

use pislerp_estimator::{GyroOnlyParams, MadgwickParams, MahonyParams, PiSlerpParams};
use toml::{Table, Value};

fn table<T: serde::Serialize>(v: &T) -> Table {
    match Value::try_from(v).unwrap() {
        Value::Table(t) => t,
        other => panic!("not a table: {other}"),
    }
}

/// The `Default` of each documented parameter struct, by its name in the source.
fn defaults() -> Vec<(&'static str, Table)> {
    let pi = table(&PiSlerpParams::default());
    let part = |k: &str| pi[k].as_table().unwrap_or_else(|| panic!("the default set has `{k}`")).clone();
    vec![
        ("MagGate", part("mag_gate")),
        ("RestDetection", part("rest")),
        ("HardIron", part("hard_iron")),
        ("MagCalibration", part("mag_calibration")),
        ("HeadingTrust", part("heading_trust")),
        ("CoarseGyro", part("coarse_gyro")),
        ("PiSlerpParams", pi),
        ("MadgwickParams", table(&MadgwickParams::default())),
        ("MahonyParams", table(&MahonyParams::default())),
        ("GyroOnlyParams", table(&GyroOnlyParams::default())),
    ]
}

/// A documented field: its struct, name and doc text.
struct Field {
    file: String,
    strukt: String,
    name: String,
    doc: String,
}

fn fields(file: &str) -> Vec<Field> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../pislerp-estimator/src").join(file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let (mut out, mut strukt, mut doc) = (Vec::new(), String::new(), String::new());
    for line in text.lines().map(str::trim) {
        if let Some(d) = line.strip_prefix("///") {
            doc.push(' ');
            doc.push_str(d.trim());
            continue;
        }
        if let Some(rest) = line.strip_prefix("pub struct ") {
            strukt = rest.split(|c: char| !c.is_alphanumeric()).next().unwrap_or("").to_string();
        } else if let Some(rest) = line.strip_prefix("pub ")
            && let Some((name, _)) = rest.split_once(": ")
            && line.ends_with(',')
            && name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        {
            out.push(Field {
                file: file.into(),
                strukt: strukt.clone(),
                name: name.into(),
                doc: doc.clone(),
            });
        } else if line == "}" {
            strukt.clear();
        }
        if !line.starts_with("#[") {
            doc.clear();
        }
    }
    out
}

/// The text after `(default` up to the end of its clause.
fn default_text(doc: &str) -> Option<String> {
    let at = doc.find("(default")?;
    let rest = &doc[at + "(default".len()..];
    Some(rest.trim_start_matches([':', ' ']).to_string())
}

/// Compares one field's documented default with `value` (`None`: the field is absent, off).
fn check(text: &str, value: Option<&Value>) -> Result<(), String> {
    let clause: String = text.chars().take_while(|c| !matches!(c, ',' | ';' | ')' | ':')).collect();
    let word = clause.trim().trim_matches('`');
    match value {
        None => {
            (word == "none" || word == "off").then_some(()).ok_or(format!("documented `{word}`, code: none"))
        }
        Some(Value::Float(x)) => {
            let n: f64 =
                word.trim_end_matches(" s").parse().map_err(|_| format!("documented `{word}`, code {x}"))?;
            (n == *x).then_some(()).ok_or(format!("documented {n}, code {x}"))
        }
        Some(Value::Integer(x)) => {
            let n: f64 = word.parse().map_err(|_| format!("documented `{word}`, code {x}"))?;
            (n == *x as f64).then_some(()).ok_or(format!("documented {n}, code {x}"))
        }
        Some(Value::Boolean(b)) => {
            (word == b.to_string()).then_some(()).ok_or(format!("documented `{word}`, code {b}"))
        }
        Some(Value::String(s)) => {
            let spoken = s.replace('-', " ");
            clause.contains(&spoken).then_some(()).ok_or(format!("documented `{clause}`, code `{s}`"))
        }
        Some(Value::Table(t)) => {
            if word == "on" {
                return Ok(());
            }
            // A nested form: its variant named in words, then `key` NUMBER pairs.
            let (variant, inner) = t.iter().next().ok_or("an empty table")?;
            if !clause.contains(&variant.replace('_', " ")) {
                return Err(format!("documented `{clause}`, code `{variant}`"));
            }
            let inner = inner.as_table().ok_or("not a nested form")?;
            for (k, v) in inner {
                let after = text.split(&format!("`{k}` ")).nth(1).ok_or(format!("`{k}` not documented"))?;
                let n: f64 = after
                    .split_whitespace()
                    .next()
                    .unwrap_or("")
                    .parse()
                    .map_err(|_| format!("`{k}`: no number"))?;
                if Some(n) != v.as_float() {
                    return Err(format!("`{k}`: documented {n}, code {v}"));
                }
            }
            Ok(())
        }
        Some(other) => Err(format!("unexpected value {other}")),
    }
}

#[test]
fn every_documented_default_is_the_codes() {
    let defaults = defaults();
    let files = [
        "pi_slerp/params.rs",
        "pi_slerp/hard_iron.rs",
        "pi_slerp/mag_calibration.rs",
        "pi_slerp/heading_trust.rs",
        "pi_slerp/coarse_gyro.rs",
        "madgwick.rs",
        "mahony.rs",
        "gyro_only.rs",
    ];
    let (mut checked, mut wrong) = (0, Vec::new());
    for field in files.iter().flat_map(|f| fields(f)) {
        let Some((_, values)) = defaults.iter().find(|(s, _)| *s == field.strukt) else { continue };
        let Some(text) = default_text(&field.doc) else { continue };
        checked += 1;
        if let Err(e) = check(&text, values.get(&field.name)) {
            wrong.push(format!("{}: {}::{}: {e}", field.file, field.strukt, field.name));
        }
    }
    assert!(wrong.is_empty(), "documented defaults that differ from the code:\n{}", wrong.join("\n"));
    // Every field of the seven structs but the gains' own (inside the enum) states its default.
    assert!(checked >= 45, "only {checked} documented defaults found: is the parser still reading the docs?");
}

#[test]
fn a_changed_default_is_caught() {
    assert!(check("0.08: the best", Some(&Value::Float(0.08))).is_ok());
    assert!(check("0.1)", Some(&Value::Float(0.08))).is_err());
    assert!(check("`false`: at rest", Some(&Value::Boolean(true))).is_err());
    assert!(check("gravity first)", Some(&Value::String("field-first".into()))).is_err());
    assert!(check("none, the heading", Some(&Value::Float(3.0))).is_err());
}
