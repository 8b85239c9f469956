//! `denoc info` gives mass properties in the frame the file writes them in (issue 14: PUMA
//! link 3 printed (0, 0.07, 0.0141), the compiled joint frame, where the DH file has
//! (−0.0203, −0.0141, 0.07)); `--frame joint` gives the kernels' frame, and the header names
//! which one is shown.

mod common;

use common::denoc;

fn link_row(out: &str, link: &str) -> String {
    let section = out.split("\nLinks (").nth(1).expect("a Links section");
    section.lines().find(|l| l.split_whitespace().nth(1) == Some(link)).expect("the link's row").to_string()
}

#[test]
fn puma_link3_in_the_dh_frame_by_default_and_in_the_joint_frame_on_request() {
    let text = denoc(["info", "puma560", "-q"]).expect_code(0).stdout;
    assert!(text.contains("in DH frame i as the file writes them"), "{text}");
    assert!(link_row(&text, "link3").contains("(-0.0203, -0.0141, 0.07)"), "{}", link_row(&text, "link3"));

    let text = denoc(["info", "puma560", "-q", "--frame", "joint"]).expect_code(0).stdout;
    assert!(text.contains("in the joint frame (origin on joint axis i"), "{text}");
    assert!(link_row(&text, "link3").contains("(0, 0.07, 0.0141)"), "{}", link_row(&text, "link3"));
}

#[test]
fn a_urdf_shows_its_own_link_frame() {
    let text = denoc(["info", "ur5", "-q"]).expect_code(0).stdout;
    assert!(text.contains("in the link frame as the file writes them"), "{text}");
}
