//! An estimator's parameters from the flat table of its `[[estimators]]` entry, read into the
//! estimator crate's own parameter types (their `serde` derives): the keys, their units and
//! their defaults are those types' fields, written once, there.
//!
//! - Madgwick, Mahony and gyro-only: the table is the parameter struct itself (every key a
//!   field, a missing key its default).
//! - PI-SLERP: a preset's [`PiSlerpParams`] is serialized to a TOML table, the entry's keys are
//!   merged over it, and the result is deserialized. The flat keys map onto the nested fields:
//!   `kp`/`ki` select per-sample gains and `tau_s`/`bias_tau_s` time-constant gains (the field
//!   `gains`); `mag_gate`, `rest` and `hard_iron` are `true`/`false` (the part on, with its
//!   defaults if the preset has it off, or off), and `<part>_<field>` sets one field of a part
//!   (`rest_tau_s` is `rest.tau_s`); an optional parameter given as 0 is off (`heading_tau_s =
//!   0`); every other key is a field of [`PiSlerpParams`].
//!
//! The valid keys ([`pi_slerp_keys`], [`field_names`]) are read from the same types, so the
//! sweep's list of parameters and the unknown-key errors cannot drift from them.

use std::sync::OnceLock;

use pislerp_estimator::PiSlerpParams;
use serde::Deserialize;
use serde::de::{self, Deserializer, Visitor};
use toml::{Table, Value};

/// The per-sample gains taken when `kp` or `ki` is given over a preset with time-constant gains
/// and the other is not: 20 s and 300 s time constants expressed per sample at 60 Hz,
/// `kp = 1 - exp(-dt/tau)`; also the gains of `preset = "paper"`.
pub const PAPER_DEFAULT_KP: f64 = 8.329_862e-4;
/// See [`PAPER_DEFAULT_KP`]: `dt^2 / (tau tau_b)` at 60 Hz.
pub const PAPER_DEFAULT_KI: f64 = 4.629_630e-8;
/// The time constants taken when `tau_s` or `bias_tau_s` is given over a preset with per-sample
/// gains and the other is not, s.
const FALLBACK_TIME_CONSTANTS_S: (f64, f64) = (20.0, 300.0);

/// The field names of a struct that derives `Deserialize`, as serde lists them (a deserializer
/// that only records what `deserialize_struct` is asked for).
pub fn field_names<'de, T: Deserialize<'de>>() -> &'static [&'static str] {
    let mut names: &'static [&'static str] = &[];
    let _ = T::deserialize(FieldNames(&mut names));
    names
}

struct FieldNames<'a>(&'a mut &'static [&'static str]);

#[derive(Debug)]
struct Recorded;

impl std::fmt::Display for Recorded {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("field names recorded")
    }
}

impl std::error::Error for Recorded {}

impl de::Error for Recorded {
    fn custom<T: std::fmt::Display>(_: T) -> Self {
        Recorded
    }
}

impl<'de> Deserializer<'de> for FieldNames<'_> {
    type Error = Recorded;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Recorded> {
        Err(Recorded)
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Recorded> {
        *self.0 = fields;
        Err(Recorded)
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf option
        unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier ignored_any
    }
}

/// A parameter struct (Madgwick, Mahony, gyro-only) from its flat table; `Err` is one line.
pub fn flat_params<'de, P: Deserialize<'de>>(table: Table) -> Result<P, String> {
    P::deserialize(Value::Table(table)).map_err(|e| crate::io::one_line(&e.to_string()))
}

/// A parameter set as the TOML table of its fields (`None` fields absent).
fn to_table(p: &PiSlerpParams) -> Table {
    match Value::try_from(p) {
        Ok(Value::Table(t)) => t,
        // A struct of numbers, booleans, strings and such structs always serializes to a table.
        _ => Table::new(),
    }
}

/// What the flat keys of a `pi-slerp` entry map onto, read once from the types.
struct Schema {
    /// The fields of [`PiSlerpParams`].
    fields: &'static [&'static str],
    /// The parts that are on or off (`mag_gate`, `rest`, `hard_iron`) with their default tables.
    parts: Vec<(String, Table)>,
    /// The optional fields (absent from a set: off), for which 0 means off.
    optional: Vec<&'static str>,
    /// The gain forms: the variant's name in `gains` and its keys with the values taken when a
    /// key switches to it.
    gain_forms: [(&'static str, [(&'static str, f64); 2]); 2],
}

fn schema() -> &'static Schema {
    static SCHEMA: OnceLock<Schema> = OnceLock::new();
    SCHEMA.get_or_init(|| {
        let default = to_table(&PiSlerpParams::default());
        let parts = default
            .iter()
            .filter(|(k, v)| *k != "gains" && v.is_table())
            .filter_map(|(k, v)| v.as_table().map(|t| (k.clone(), t.clone())))
            .collect();
        let fields = field_names::<PiSlerpParams>();
        let optional = fields
            .iter()
            .copied()
            .filter(|f| {
                let mut t = default.clone();
                t.remove(*f);
                PiSlerpParams::deserialize(Value::Table(t)).is_ok()
            })
            .collect();
        let gain_forms = [
            ("per_sample", [("kp", PAPER_DEFAULT_KP), ("ki", PAPER_DEFAULT_KI)]),
            (
                "time_constants",
                [("tau_s", FALLBACK_TIME_CONSTANTS_S.0), ("bias_tau_s", FALLBACK_TIME_CONSTANTS_S.1)],
            ),
        ];
        Schema { fields, parts, optional, gain_forms }
    })
}

/// The gains table of a form with its fallback values.
fn gain_table(variant: &str, keys: &[(&str, f64)]) -> Table {
    let inner: Table = keys.iter().map(|(k, v)| (k.to_string(), Value::Float(*v))).collect();
    Table::from_iter([(variant.to_string(), Value::Table(inner))])
}

/// Every key a `pi-slerp` entry accepts besides `name`, `label` and `preset`, in the order of
/// [`PiSlerpParams`]'s fields.
pub fn pi_slerp_keys() -> &'static [String] {
    static KEYS: OnceLock<Vec<String>> = OnceLock::new();
    KEYS.get_or_init(|| {
        let s = schema();
        let mut keys = Vec::new();
        for field in s.fields {
            if *field == "gains" {
                keys.extend(s.gain_forms.iter().flat_map(|(_, f)| f.iter().map(|(k, _)| k.to_string())));
            } else if let Some((_, part)) = s.parts.iter().find(|(p, _)| p == field) {
                keys.push(field.to_string());
                keys.extend(part.keys().map(|k| format!("{field}_{k}")));
            } else {
                keys.push(field.to_string());
            }
        }
        keys
    })
}

fn is_zero(v: &Value) -> bool {
    matches!(v, Value::Integer(0)) || matches!(v, Value::Float(x) if *x == 0.0)
}

/// `base` with the flat keys of `overrides` applied (module docs); `Err` is one line naming the
/// key.
pub fn pi_slerp_params(base: &PiSlerpParams, overrides: &Table) -> Result<PiSlerpParams, String> {
    let s = schema();
    let mut t = to_table(base);
    // Gains: one form, switched to when one of its keys is given.
    let given: Vec<usize> = (0..s.gain_forms.len())
        .filter(|&k| s.gain_forms[k].1.iter().any(|(g, _)| overrides.contains_key(*g)))
        .collect();
    if given.len() > 1 {
        return Err("`kp`/`ki` (per-sample gains) and `tau_s`/`bias_tau_s` (time-constant gains) exclude each other: give one pair".into());
    }
    if let Some(&k) = given.first() {
        let (variant, keys) = &s.gain_forms[k];
        if t.get("gains").and_then(|g| g.get(*variant)).is_none() {
            t.insert("gains".into(), Value::Table(gain_table(variant, keys)));
        }
        if let Some(Value::Table(g)) = t.get_mut("gains").and_then(|g| g.get_mut(*variant)) {
            for (key, _) in keys {
                if let Some(v) = overrides.get(*key) {
                    g.insert(key.to_string(), v.clone());
                }
            }
        }
    }
    let is_gain_key = |k: &str| s.gain_forms.iter().any(|(_, f)| f.iter().any(|(g, _)| *g == k));
    let mut part_fields = Vec::new();
    for (key, value) in overrides {
        if is_gain_key(key) {
            continue;
        }
        if let Some((_, defaults)) = s.parts.iter().find(|(p, _)| p == key) {
            match value {
                Value::Boolean(true) => {
                    t.entry(key.clone()).or_insert_with(|| Value::Table(defaults.clone()));
                }
                Value::Boolean(false) => {
                    t.remove(key);
                }
                other => return Err(format!("`{key}`: expected true or false, got {other}")),
            }
        } else if s.fields.contains(&key.as_str()) {
            if is_zero(value) && s.optional.contains(&key.as_str()) {
                t.remove(key);
            } else {
                t.insert(key.clone(), value.clone());
            }
        } else if let Some((part, field)) = s.parts.iter().find_map(|(p, d)| {
            key.strip_prefix(p.as_str())
                .and_then(|rest| rest.strip_prefix('_'))
                .filter(|f| d.contains_key(*f))
                .map(|f| (p, f))
        }) {
            part_fields.push((key, part, field, value));
        } else {
            return Err(format!("unknown key `{key}` (expected one of {})", pi_slerp_keys().join(", ")));
        }
    }
    for (key, part, field, value) in part_fields {
        match t.get_mut(part.as_str()) {
            Some(Value::Table(p)) => {
                p.insert(field.to_string(), value.clone());
            }
            _ => {
                return Err(format!(
                    "`{key}`: `{part}` is off in this preset (set `{part} = true` to use it)"
                ));
            }
        }
    }
    PiSlerpParams::deserialize(Value::Table(t)).map_err(|e| {
        // Name the key: the first override that fails on its own.
        let alone = |k: &String| Table::from_iter([(k.clone(), overrides[k].clone())]);
        let culprit = match overrides.len() {
            1 => overrides.keys().next(),
            _ => overrides.keys().find(|k| pi_slerp_params(base, &alone(k)).is_err()),
        };
        let msg = crate::io::one_line(&e.to_string());
        match culprit {
            Some(k) => format!("`{k}`: {msg}"),
            None => msg,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use pislerp_estimator::MadgwickParams;

    #[test]
    fn field_names_are_serdes() {
        assert_eq!(field_names::<MadgwickParams>(), ["beta_rad_s", "use_mag", "max_dt_s"]);
        let keys = pi_slerp_keys();
        for k in [
            "kp",
            "ki",
            "tau_s",
            "bias_tau_s",
            "rest",
            "rest_tau_s",
            "mag_gate_max_norm_error",
            "heading_tau_s",
        ] {
            assert!(keys.iter().any(|x| x == k), "{k}: {keys:?}");
        }
        assert!(!keys.iter().any(|x| x == "gains"), "{keys:?}");
    }

    #[test]
    fn no_override_is_the_base_bit_for_bit() {
        for base in [
            PiSlerpParams::default(),
            PiSlerpParams::hand_held(),
            PiSlerpParams::consumer(),
            PiSlerpParams::paper(PAPER_DEFAULT_KP, PAPER_DEFAULT_KI),
        ] {
            assert_eq!(pi_slerp_params(&base, &Table::new()).unwrap(), base);
        }
    }

    #[test]
    fn flat_keys_reach_nested_fields() {
        let t: Table =
            toml::from_str("rest_tau_s = 5\nmag_gate = false\nheading_tau_s = 12\nacc_lowpass_tau_s = 0\n")
                .unwrap();
        let p = pi_slerp_params(&PiSlerpParams::default(), &t).unwrap();
        assert_eq!(p.rest.map(|r| r.tau_s), Some(5.0));
        assert_eq!(p.mag_gate, None);
        assert_eq!((p.heading_tau_s, p.acc_lowpass_tau_s), (Some(12.0), None));
        let paper = PiSlerpParams::paper(PAPER_DEFAULT_KP, PAPER_DEFAULT_KI);
        let e = pi_slerp_params(&paper, &toml::from_str("rest_tau_s = 5\n").unwrap()).unwrap_err();
        assert!(e.contains("`rest_tau_s`: `rest` is off in this preset"), "{e}");
        let e = pi_slerp_params(&paper, &toml::from_str("kp = 0.1\ntau_s = 5\n").unwrap()).unwrap_err();
        assert!(e.contains("exclude each other"), "{e}");
        let e = pi_slerp_params(&paper, &toml::from_str("construction = \"up\"\n").unwrap()).unwrap_err();
        assert!(e.starts_with("`construction`: ") && e.contains("gravity-first"), "{e}");
    }

    #[test]
    fn the_start_speed_up_is_set_and_switched_off_by_its_keys() {
        let on = toml::from_str("start_speed_up = 2\nstart_speed_up_s = 30\n").unwrap();
        let p = pi_slerp_params(&PiSlerpParams::default(), &on).unwrap();
        assert_eq!((p.start_speed_up, p.start_speed_up_s), (Some(2.0), 30.0));
        let off = toml::from_str("start_speed_up = 0\n").unwrap();
        assert_eq!(pi_slerp_params(&PiSlerpParams::consumer(), &off).unwrap().start_speed_up, None);
        let e = pi_slerp_params(
            &PiSlerpParams::default(),
            &toml::from_str("start_speed_up = \"fast\"\n").unwrap(),
        )
        .unwrap_err();
        assert!(e.contains("start_speed_up"), "{e}");
    }
}
