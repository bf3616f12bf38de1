//! The URDF parsers' own test cases (`../shared/urdf-peer-cases`: urdfdom,
//! urdf_parser_py, yourdfpy, robot_model, Pinocchio, urdf-rs), each judged
//! against urdfdom 6.0.0's verdict as that folder's README says: where
//! urdfdom loads a file, `validate` and `info` load it (findings allowed,
//! no refusal); where it refuses a file, `validate` reports an
//! error-severity finding. Every case must agree; the test prints the
//! count and lists each case that does not.

use std::path::PathBuf;

use urdf_tool::diagnostic::Severity;
use urdf_tool::robot_file::{self, OpenOptions};
use urdf_tool::validate::{ValidateOptions, validate_file};

use crate::common;

/// urdf-tool's verdict on one case: whether `validate` and `info` load it,
/// and whether `validate` reports an error.
fn verdict(path: &std::path::Path) -> (bool, bool) {
    let options = ValidateOptions {
        round_trip: None,
        ..ValidateOptions::default()
    };
    let report = validate_file(path, &options);
    let info_loads = robot_file::load_lenient(
        path,
        urdf_tool::source::DEFAULT_MAX_FILE_SIZE,
        &OpenOptions::default(),
    )
    .is_ok();
    let errors = report
        .diagnostics
        .iter()
        .any(|d| d.severity == Severity::Error);
    (!report.fatal && info_loads, errors)
}

#[test]
#[ignore = "needs ../shared/urdf-peer-cases"]
fn peer_cases_load_where_urdfdom_loads_and_are_errors_where_it_refuses() {
    let dir = common::shared_dir("urdf-peer-cases");
    let cases: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("cases.json")).unwrap()).unwrap();
    let cases = cases["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 273, "the folder holds 273 cases");
    let mut agree = 0;
    let mut wrong = Vec::new();
    for case in cases {
        let id = case["id"].as_str().unwrap();
        let path: PathBuf = dir.join(case["file"].as_str().unwrap());
        let accepts = case["urdfdom_6_0_0_accepts"].as_bool().unwrap();
        let (loads, errors) = verdict(&path);
        let agrees = if accepts { loads } else { errors };
        if agrees {
            agree += 1;
        } else {
            wrong.push(format!(
                "{id}: urdfdom {}, urdf-tool {} ({})",
                if accepts { "loads it" } else { "refuses it" },
                if loads { "loads it" } else { "refuses it" },
                if errors { "errors" } else { "no error" },
            ));
        }
    }
    println!("urdfdom 6.0.0 agreement: {agree} of {} cases", cases.len());
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
