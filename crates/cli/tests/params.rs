//! The declared parameters (`stewart params`): docs/parameters.md is the table's own
//! output, and one value gets one verdict from every front that reads it: the scenario
//! file, the protocol's `hello`, the command line.

mod common;

use common::stewart;
use proptest::prelude::*;
use stewart_climb::params::*;
use stewart_climb::protocol::{Hello, MissionSpec, RobotSpec, PROTOCOL};
use stewart_kinematics::param::Param;

#[test]
fn docs_parameters_md_is_the_declared_table() {
    let out = stewart().args(["params", "--markdown"]).output().unwrap();
    assert!(out.status.success());
    let generated = String::from_utf8(out.stdout).unwrap();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/parameters.md");
    if std::env::var_os("STEWART_BLESS").is_some() {
        std::fs::write(path, &generated).unwrap();
    }
    let written = std::fs::read_to_string(path).unwrap();
    assert!(
        written == generated,
        "docs/parameters.md differs from `stewart params --markdown` \
         (regenerate it: STEWART_BLESS=1 cargo test -p stewart-cli --test params)"
    );
}

#[test]
fn params_json_lists_every_range_with_its_bounds() {
    let v = common::json_stdout(stewart().args(["params", "--json"]));
    let groups = v["groups"].as_array().unwrap();
    let all: Vec<&serde_json::Value> = groups
        .iter()
        .flat_map(|g| g["params"].as_array().unwrap())
        .collect();
    let noise = all
        .iter()
        .find(|p| p["field"] == "sensors.noise_sigma")
        .unwrap();
    assert_eq!(noise["min"], SENSOR_NOISE_SIGMA.min);
    assert_eq!(noise["max"], SENSOR_NOISE_SIGMA.max);
    assert_eq!(noise["range"], "[0, 0.05] m");
    assert!(all.len() >= stewart_climb::params::ALL.len());
}

/// A scalar the scenario file and the `hello` both carry: its table and key in the file,
/// how to set it in a `hello`.
struct Shared {
    param: Param,
    table: &'static str,
    key: &'static str,
    set: fn(&mut Hello, f64),
    /// Whether a value inside the range can still be refused by a relation to another
    /// field (`min_range` below `max_range`): then only the two verdicts must agree.
    related: bool,
}

fn shared() -> Vec<Shared> {
    vec![
        Shared {
            param: DRIVE_MAX_VELOCITY,
            table: "drive",
            key: "max_velocity",
            set: |h, v| h.robot.max_velocity = v,
            related: false,
        },
        Shared {
            param: DRIVE_MAX_ACCELERATION,
            table: "drive",
            key: "max_acceleration",
            set: |h, v| h.robot.max_acceleration = v,
            related: false,
        },
        Shared {
            param: DRIVE_MAX_JERK,
            table: "drive",
            key: "max_jerk",
            set: |h, v| h.robot.max_jerk = v,
            related: false,
        },
        Shared {
            param: DRIVE_CLAMP_SWAP_S,
            table: "drive",
            key: "clamp_swap_s",
            set: |h, v| h.robot.clamp_swap_s = v,
            related: false,
        },
        Shared {
            param: SENSOR_LOST_ECHO_PROBABILITY,
            table: "sensors",
            key: "lost_echo_probability",
            set: |h, v| h.robot.ranger_lost_echo_probability = Some(v),
            related: false,
        },
        Shared {
            param: SENSOR_MIN_RANGE,
            table: "sensors",
            key: "min_range",
            set: |h, v| h.robot.ranger_min_range = Some(v),
            related: true,
        },
        Shared {
            param: SENSOR_MAX_RANGE,
            table: "sensors",
            key: "max_range",
            set: |h, v| h.robot.ranger_max_range = Some(v),
            related: true,
        },
        Shared {
            param: CLIMB_TURN_DEG,
            table: "climb",
            key: "turn_deg",
            set: |h, v| h.mission.turn_deg = v,
            related: false,
        },
        Shared {
            param: CLIMB_REFERENCE_BEND_RADIUS,
            table: "climb",
            key: "reference_bend_radius",
            set: |h, v| h.mission.reference_bend_radius = v,
            related: false,
        },
    ]
}

const PIPE: &str = "name = \"p\"\n[structure]\nkind = \"straight\"\nlength = 2.0\nradius = 0.2\n";

/// The file's verdict on `table.key = v`.
fn file_verdict(s: &Shared, v: f64) -> Result<(), String> {
    let text = format!("{PIPE}[{}]\n{} = {}\n", s.table, s.key, toml_number(v));
    stewart_formats::climb::parse(&text, "t.toml", "t")
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// The `hello`'s verdict on the same value, every other field the built-in robot's.
fn hello_verdict(s: &Shared, v: f64) -> Result<(), String> {
    let sc = stewart_formats::climb::parse(PIPE, "t.toml", "t").unwrap();
    let r = &sc.robot;
    let mut hello = Hello {
        protocol: PROTOCOL.into(),
        robot: RobotSpec::of(&r.geometry, &r.joints, &r.rangers, &r.drive),
        mission: MissionSpec::of(&sc.config, 1000, None),
        lengths: [0.6; 6],
    };
    (s.set)(&mut hello, v);
    hello.setup().map(|_| ())
}

/// `v` as TOML writes it (`nan`, `inf`, `-inf`, or a float literal).
fn toml_number(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{v:e}")
    }
}

/// Values across and beyond a range: its edges and a step beyond each, 0, negatives,
/// 1e±300, NaN, infinities, and any number within or around it.
fn values(p: Param) -> impl Strategy<Value = f64> {
    let span = p.max - p.min;
    let step = |x: f64| x.abs() * 1e-9 + 1e-12;
    prop_oneof![
        Just(p.min),
        Just(p.min - step(p.min)),
        Just(p.min + step(p.min)),
        Just(p.max),
        Just(p.max + step(p.max)),
        Just(0.0),
        Just(-1.0),
        Just(1e300),
        Just(-1e300),
        Just(1e-300),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        (p.min - span..p.max + span),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// The file and the `hello` give one verdict on every value, and a value outside the
    /// declared range is refused by both with the range's own words.
    #[test]
    fn the_file_and_the_hello_give_one_verdict(
        (k, v) in (0..shared().len()).prop_flat_map(|k| (Just(k), values(shared()[k].param)))
    ) {
        let s = &shared()[k];
        let file = file_verdict(s, v);
        let hello = hello_verdict(s, v);
        prop_assert_eq!(file.is_ok(), hello.is_ok(), "{} = {}: file {:?}, hello {:?}", s.key, v, file, hello);
        if !s.param.contains(v) {
            let want = s.param.requirement();
            prop_assert!(file.as_ref().unwrap_err().contains(&want), "{:?}", file);
            prop_assert!(hello.as_ref().unwrap_err().contains(&want), "{:?}", hello);
        } else if !s.related {
            prop_assert!(file.is_ok(), "{} = {} is in range: {:?}", s.key, v, file);
        }
    }
}

/// The command line's options with a declared range: the option and the declaration give
/// one verdict, exit code 2 and the range's words for a value outside.
#[test]
fn command_line_options_refuse_what_their_declaration_refuses() {
    use stewart_kinematics::param::statics::{GRAVITY, MASS};
    let pose = "0,0,0.5,0,0,0";
    for v in [-1.0, 0.0, 75.0, MASS.max, MASS.max * 1.5, 1e300] {
        let out = stewart()
            .args(["ik", "--pose", pose, "--mass", &format!("{v:e}")])
            .output()
            .unwrap();
        let code = out.status.code().unwrap();
        assert_eq!(code == 0, MASS.contains(v), "--mass {v}: exit {code}");
        if code != 0 {
            assert_eq!(code, 2);
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(err.contains(&MASS.requirement()), "{err}");
        }
    }
    for g in [-9.81, 150.0, -150.0] {
        let out = stewart()
            .args([
                "ik",
                "--pose",
                pose,
                "--mass",
                "10",
                "--gravity",
                &format!("0,0,{g}"),
            ])
            .output()
            .unwrap();
        assert_eq!(
            out.status.code() == Some(0),
            GRAVITY.contains(g),
            "--gravity z {g}"
        );
        if !GRAVITY.contains(g) {
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(
                err.contains("--gravity: gz") && err.contains(&GRAVITY.requirement()),
                "{err}"
            );
        }
    }
}

/// Every scalar of the climbing scenario's robot and climb tables that the palm scenario
/// writes, with its declared range: `(param, table, key)`.
fn palm_scalars() -> Vec<(Param, String, String)> {
    let palm = stewart_formats::builtin::CLIMBING[0].text;
    let mut table = String::new();
    let mut out = Vec::new();
    for line in palm.lines() {
        let line = line.split('#').next().unwrap().trim();
        if let Some(t) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            table = t.to_string();
            continue;
        }
        let Some((key, value)) = line.split_once('=') else {
            continue;
        };
        let (key, value) = (key.trim(), value.trim());
        if value.parse::<f64>().is_err() || table == "structure" {
            continue;
        }
        let field = format!("{table}.{key}");
        if let Some(p) = stewart_climb::params::ALL.iter().find(|p| p.field == field) {
            out.push((*p, table.clone(), key.to_string()));
        }
    }
    out
}

#[test]
fn the_palm_writes_most_declared_scalars() {
    // A guard on the class test below: it draws from this list.
    let n = palm_scalars().len();
    assert!(n >= 25, "{n} scalars");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// A value outside its declared range, in the palm scenario's own table, is refused by
    /// the file with the field, its line and the range's words.
    #[test]
    fn a_value_outside_its_declared_range_is_refused_by_the_file(
        (k, v) in (0..palm_scalars().len()).prop_flat_map(|k| {
            let p = palm_scalars()[k].0;
            (Just(k), values(p).prop_filter("outside", move |v| !p.contains(*v)))
        })
    ) {
        let (p, table, key) = &palm_scalars()[k];
        let palm = stewart_formats::builtin::CLIMBING[0].text;
        let mut in_table = false;
        let text: String = palm
            .lines()
            .map(|l| {
                if l.starts_with('[') {
                    in_table = l.trim() == format!("[{table}]");
                }
                let replaced = in_table && l.split('=').next().map(str::trim) == Some(key.as_str());
                if replaced { format!("{key} = {}", toml_number(v)) } else { l.to_string() }
            })
            .collect::<Vec<_>>()
            .join("\n");
        let e = stewart_formats::climb::parse(&text, "palm.toml", "palm").map(|_| ()).unwrap_err().to_string();
        prop_assert!(e.contains(&p.requirement()), "{}.{} = {}: {}", table, key, v, e);
        prop_assert!(e.starts_with("palm.toml: line "), "{}", e);
        prop_assert!(e.contains(&format!("{table}.{key}")) || e.contains(key.as_str()), "{}", e);
    }
}
