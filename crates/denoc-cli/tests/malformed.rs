//! Malformed model files through the real binary: every one is refused with exit 2 (or found
//! by `check` with exit 1), a message on stderr naming the file and the link, joint or field
//! at fault, and never a panic.

mod common;

use common::{arg, denoc};

/// Where a problem is caught: by the parser (every command exits 2, `check` too) or by the
/// validation of the parsed model (`check` lists it and exits 1, the others exit 2).
#[derive(Clone, Copy, PartialEq, Debug)]
enum Stage {
    Parse,
    Validate,
}
use Stage::{Parse, Validate};

/// One malformed input: a file name, its text, extra arguments, the stage that catches it
/// and the words its message must contain (besides the file name).
struct Case {
    file: &'static str,
    text: String,
    args: &'static [&'static str],
    stage: Stage,
    says: &'static [&'static str],
}

const GOOD_INERTIAL: &str =
    r#"<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>"#;

/// A one-joint URDF: base — j1 (`joint_type`, `joint_extra` inside the joint) — l1 (`inertial`).
fn urdf(joint_type: &str, joint_extra: &str, inertial: &str) -> String {
    format!(
        r#"<robot name="t">
  <link name="base"/>
  <joint name="j1" type="{joint_type}">
    <parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>{joint_extra}
  </joint>
  <link name="l1">{inertial}</link>
</robot>
"#
    )
}

fn inertial_with_mass(mass: &str) -> String {
    format!(
        r#"<inertial><mass value="{mass}"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>"#
    )
}

fn good_urdf() -> String {
    urdf("revolute", "", GOOD_INERTIAL)
}

/// A URDF whose first link carries two moving joints (tips `la` and `lb`).
fn branching_urdf() -> String {
    let branch = |j: &str, l: &str| {
        format!(
            r#"<joint name="{j}" type="revolute"><parent link="l1"/><child link="{l}"/><axis xyz="0 1 0"/></joint>
  <link name="{l}">{GOOD_INERTIAL}</link>
"#
        )
    };
    good_urdf().replace("</robot>", &format!("{}{}</robot>", branch("ja", "la"), branch("jb", "lb")))
}

/// A one-link frames-form TOML model, one key replaced.
fn toml_with(find: &str, replace: &str) -> String {
    let text = r#"name = "t"

[[link]]
name = "l1"
joint = "j1"
type = "revolute"
mass = 1.0
com = [0.1, 0, 0]
inertia = { xx = 0.01, yy = 0.01, zz = 0.01 }
"#;
    assert!(text.contains(find), "test setup: '{find}' is in the template");
    text.replacen(find, replace, 1)
}

fn cases() -> Vec<Case> {
    let c = |file, text: String, stage, says| Case { file, text, args: &[], stage, says };
    let mut v = vec![
        // ---- URDF
        c("broken.urdf", good_urdf().replace("</joint>", "</joynt>"), Parse, &["XML", "joint"]),
        c("not_xml.urdf", "this is not XML\n".into(), Parse, &["XML"]),
        c("empty.urdf", String::new(), Parse, &["empty"]),
        c("unknown_type.urdf", urdf("screw", "", GOOD_INERTIAL), Parse, &["j1", "screw"]),
        c("mimic.urdf", urdf("revolute", r#"<mimic joint="j0"/>"#, GOOD_INERTIAL), Parse, &["j1", "mimic"]),
        c("floating.urdf", urdf("floating", "", GOOD_INERTIAL), Parse, &["j1", "floating"]),
        c("planar.urdf", urdf("planar", "", GOOD_INERTIAL), Parse, &["j1", "planar"]),
        c("branching.urdf", branching_urdf(), Parse, &["--tip", "la", "lb"]),
        c("missing_link.urdf", good_urdf().replace(r#"<child link="l1"/>"#, r#"<child link="l9"/>"#), Parse, &["j1", "l9"]),
        c("missing_parent.urdf", good_urdf().replace(r#"<parent link="base"/>"#, ""), Parse, &["j1", "parent"]),
        c("negative_mass.urdf", urdf("revolute", "", &inertial_with_mass("-1")), Parse, &["l1", "mass", "negative"]),
        c("zero_mass.urdf", urdf("revolute", "", &inertial_with_mass("0")), Validate, &["l1", "mass"]),
        c("nan_mass.urdf", urdf("revolute", "", &inertial_with_mass("nan")), Parse, &["l1", "mass", "finite"]),
        c("string_mass.urdf", urdf("revolute", "", &inertial_with_mass("heavy")), Parse, &["l1", "mass", "heavy"]),
        c(
            "no_mass_value.urdf",
            urdf("revolute", "", &GOOD_INERTIAL.replace(r#"<mass value="1"/>"#, "<mass/>")),
            Parse,
            &["l1", "mass", "value"],
        ),
        c("no_inertial.urdf", urdf("revolute", "", ""), Validate, &["l1", "mass"]),
        c(
            "not_psd.urdf",
            urdf("revolute", "", &GOOD_INERTIAL.replace(r#"izz="0.01""#, r#"izz="-0.01""#)),
            Validate,
            &["l1", "inertia", "positive semidefinite"],
        ),
        c("zero_axis.urdf", good_urdf().replace(r#"xyz="0 0 1""#, r#"xyz="0 0 0""#), Validate, &["j1", "axis"]),
        c("short_axis.urdf", good_urdf().replace(r#"xyz="0 0 1""#, r#"xyz="0 1""#), Parse, &["j1", "axis", "3"]),
        c(
            "reversed_limits.urdf",
            urdf("revolute", r#"<limit lower="1" upper="-1" effort="1" velocity="1"/>"#, GOOD_INERTIAL),
            Validate,
            &["j1", "limit"],
        ),
        c("fixed_only.urdf", urdf("fixed", "", GOOD_INERTIAL), Validate, &["no moving joint"]),
        c(
            "duplicate_joint.urdf",
            good_urdf().replace(
                "</robot>",
                &format!(
                    r#"<joint name="j1" type="revolute"><parent link="l1"/><child link="l2"/></joint><link name="l2">{GOOD_INERTIAL}</link></robot>"#
                ),
            ),
            Parse,
            &["j1", "twice"],
        ),
        // ---- TOML
        c("nan_mass.toml", toml_with("mass = 1.0", "mass = nan"), Validate, &["l1", "mass", "not finite"]),
        c("negative_mass.toml", toml_with("mass = 1.0", "mass = -1.0"), Validate, &["l1", "mass", "positive"]),
        c("zero_mass.toml", toml_with("mass = 1.0", "mass = 0"), Validate, &["l1", "mass", "positive"]),
        c("string_mass.toml", toml_with("mass = 1.0", r#"mass = "4.8""#), Parse, &["l1", "mass", "string"]),
        c("named_mass.toml", toml_with("mass = 1.0", r#"mass = "heavy""#), Parse, &["l1", "mass", "heavy"]),
        c("short_com.toml", toml_with("com = [0.1, 0, 0]", "com = [0.1, 0]"), Parse, &["l1", "com", "3"]),
        c("missing_com.toml", toml_with("com = [0.1, 0, 0]", ""), Parse, &["com", "missing"]),
        c("missing_type.toml", toml_with(r#"type = "revolute""#, ""), Parse, &["type", "missing"]),
        c("missing_name.toml", toml_with(r#"name = "t""#, ""), Parse, &["name", "missing"]),
        c("unknown_type.toml", toml_with(r#""revolute""#, r#""screw""#), Parse, &["l1", "screw"]),
        c("unknown_key.toml", toml_with("mass = 1.0", "mass = 1.0\nalpah = 0.5"), Parse, &["alpah"]),
        c("unknown_inertia_key.toml", toml_with("xx = 0.01", "xq = 0.01"), Parse, &["xq", "inertia"]),
        c(
            "not_psd.toml",
            toml_with("zz = 0.01", "zz = 0.01, xy = 0.5"),
            Validate,
            &["l1", "inertia", "positive semidefinite"],
        ),
        c("zero_axis.toml", toml_with("mass = 1.0", "axis = [0, 0, 0]\nmass = 1.0"), Validate, &["j1", "axis"]),
        c("nan_axis.toml", toml_with("mass = 1.0", "axis = [0, nan, 1]\nmass = 1.0"), Parse, &["l1", "axis"]),
        c("empty_chain.toml", "name = \"nothing\"\n".into(), Parse, &["[[link]]"]),
        c(
            "duplicate_joint.toml",
            toml_with("", "")
                + "\n[[link]]\nname = \"l2\"\njoint = \"j1\"\ntype = \"revolute\"\nmass = 1\ncom = [0, 0, 0]\ninertia = { xx = 0.01, yy = 0.01, zz = 0.01 }\n",
            Validate,
            &["j1", "twice"],
        ),
        c(
            "mixed_forms.toml",
            toml_with(r#"name = "t""#, "name = \"t\"\n[dh]\nconvention = \"standard\"")
                .replace("mass = 1.0", "origin = { xyz = [1, 0, 0] }\nmass = 1.0"),
            Parse,
            &["l1", "origin", "[dh]"],
        ),
        c("broken.toml", toml_with("[[link]]", "[[link]"), Parse, &["link"]),
        c("bad_angles.toml", toml_with(r#"name = "t""#, "name = \"t\"\nangles = \"grad\""), Parse, &["angles", "grad"]),
        // ---- files
        c("arm.stl", good_urdf(), Parse, &[".stl", ".urdf", ".toml"]),
    ];
    v.push(Case {
        file: "tipped.urdf",
        text: good_urdf(),
        args: &["--tip", "nowhere"],
        stage: Parse,
        says: &["nowhere"],
    });
    v
}

#[test]
fn every_malformed_file_is_refused_with_a_message_naming_file_and_place() {
    let cases = cases();
    assert!(cases.len() >= 20);
    let dir = tempfile::tempdir().unwrap();
    for case in &cases {
        let path = dir.path().join(case.file);
        std::fs::write(&path, &case.text).unwrap();
        let mut args = vec!["dynamics", arg(&path), "--q", "0.1"];
        args.extend_from_slice(case.args);
        let run = denoc(&args).expect_code(2);
        assert!(run.stdout.is_empty(), "{}: nothing on stdout", case.file);
        let stderr = &run.stderr;
        assert!(stderr.starts_with("error: "), "{}: {stderr}", case.file);
        assert!(stderr.contains(case.file), "{}: the file is named in:\n{stderr}", case.file);
        for word in case.says {
            assert!(stderr.contains(word), "{}: '{word}' not in:\n{stderr}", case.file);
        }
    }
}

#[test]
fn check_finds_validation_problems_and_refuses_unparsable_files() {
    let dir = tempfile::tempdir().unwrap();
    for case in cases() {
        let path = dir.path().join(case.file);
        std::fs::write(&path, &case.text).unwrap();
        let mut args = vec!["check", arg(&path)];
        args.extend_from_slice(case.args);
        match case.stage {
            Parse => {
                let run = denoc(&args).expect_code(2);
                assert!(run.stderr.contains(case.file), "{}: {}", case.file, run.stderr);
            }
            Validate => {
                let run = denoc(&args).expect_code(1);
                let line = run.stdout.lines().find(|l| l.starts_with("error: ")).unwrap_or_default();
                assert!(line.contains(case.file), "{}: {}", case.file, run.stdout);
                for word in case.says {
                    assert!(line.contains(word), "{}: '{word}' not in: {line}", case.file);
                }
            }
        }
    }
}

#[test]
fn a_file_that_does_not_exist_is_named() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["absent.urdf", "absent.toml"] {
        let path = dir.path().join(name);
        for cmd in [vec!["dynamics", arg(&path), "--q", "0"], vec!["check", arg(&path)]] {
            let run = denoc(&cmd).expect_code(2);
            assert!(run.stderr.starts_with("error: ") && run.stderr.contains(name), "{}", run.stderr);
        }
    }
}

#[test]
fn the_good_templates_are_accepted() {
    // the malformed cases differ from these by the one change each names
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in [("good.urdf", good_urdf()), ("good.toml", toml_with("", ""))] {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        denoc(["check", arg(&path)]).expect_code(0);
        denoc(["dynamics", arg(&path), "--q", "0.1"]).expect_code(0);
    }
    let path = dir.path().join("fork.urdf");
    std::fs::write(&path, branching_urdf()).unwrap();
    denoc(["dynamics", arg(&path), "--q", "0.1,0.2", "--tip", "lb"]).expect_code(0);
}

/// Run `denoc ARGS` in folder `dir`.
fn denoc_in(dir: &std::path::Path, args: &[&str]) -> (i32, String) {
    let out = assert_cmd::Command::cargo_bin("denoc").unwrap().current_dir(dir).args(args).output().unwrap();
    (out.status.code().expect("an exit code"), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn a_file_named_like_a_bundled_model_does_not_shadow_it() {
    let dir = tempfile::tempdir().unwrap();
    // no file: the bare name is the bundled model
    assert_eq!(denoc_in(dir.path(), &["info", "puma560"]).0, 0);
    // a file of that name: both could be meant, refused naming both
    std::fs::write(dir.path().join("puma560"), "not a model").unwrap();
    let (code, stderr) = denoc_in(dir.path(), &["check", "puma560"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("bundled model 'puma560'") && stderr.contains("'./puma560'"), "{stderr}");
    // the path form means the file
    let (code, stderr) = denoc_in(dir.path(), &["check", "./puma560"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("unknown model format (no extension)"), "{stderr}");
    // with an extension the file is read, and the bundled model is not involved
    std::fs::write(dir.path().join("puma560.toml"), "name = 1979-05-27\n").unwrap();
    let (code, stderr) = denoc_in(dir.path(), &["check", "puma560.toml"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("puma560.toml:1") && stderr.contains("is a date"), "{stderr}");
}

#[test]
fn a_directory_or_a_device_is_not_called_missing() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("arm.urdf");
    std::fs::create_dir(&folder).unwrap();
    for (path, kind) in [(arg(&folder), "a directory"), ("/dev/null", "a character device")] {
        let run = denoc(["check", path]).expect_code(2);
        assert!(run.stderr.contains(&format!("{path}: {kind}, not a model file")), "{}", run.stderr);
    }
}

#[test]
fn a_tip_for_a_toml_model_is_refused_unless_it_is_the_last_link() {
    let run = denoc(["dynamics", "puma560", "--q", "0,0,0,0,0,0", "--tip", "link3"]).expect_code(2);
    assert!(run.stderr.contains("tip link 'link3'") && run.stderr.contains("'link6'"), "{}", run.stderr);
    denoc(["dynamics", "puma560", "--q", "0,0,0,0,0,0", "--tip", "link6"]).expect_code(0);
}

#[test]
fn hostile_urdf_structure_is_refused_with_exit_2_and_a_short_message() {
    let dir = tempfile::tempdir().unwrap();
    let deep = format!("<robot name=\"x\"><link name=\"a\"/>{}{}</robot>", "<a>".repeat(32_000), "</a>".repeat(32_000));
    let roots: String = (0..9_000).map(|k| format!("<link name=\"r{k}\"/>")).collect();
    let cases = [
        ("deep.urdf", deep, "32001 levels is more than the limit of 256 levels"),
        ("roots.urdf", format!("<robot name=\"x\">{roots}</robot>"), "and 8990 more"),
        ("root.urdf", good_urdf().replace("<robot ", "<sdf ").replace("</robot>", "</sdf>"), "root element is <sdf>"),
        ("esc.urdf", good_urdf().replace("name=\"l1\"", "name=\"l&#27;[2J\""), "U+001B (ESC)"),
    ];
    for (name, text, says) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        let run = denoc(["check", arg(&path)]).expect_code(2);
        assert!(run.stderr.contains(says), "{name}: {}", run.stderr);
        assert!(run.stderr.len() < 600 && !run.stderr.contains('\u{1b}'), "{name}: {} bytes", run.stderr.len());
    }
}

#[test]
fn a_branching_urdf_without_a_tip_names_the_tips_and_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fork.urdf");
    std::fs::write(&path, branching_urdf()).unwrap();
    let run = denoc(["dynamics", arg(&path), "--q", "0.1,0.2"]).expect_code(2);
    assert!(run.stderr.contains("tree branches") && run.stderr.contains("--tip LINK"), "{}", run.stderr);
}
