//! xacro expansion times (`cargo bench --bench xacro`): in-process
//! expansion of UR5e's `ur.urdf.xacro` and of PR2 (44 xacro files), and
//! whole-process `urdf-tool xacro` and `urdf-tool validate` on the UR5e
//! top file, median of RUNS runs each. Python xacro 2.1.1 takes 44-75 ms
//! in-process and 150-205 ms as a process for UR5e on this machine (the
//! issue's figures). Needs `../shared/xacro`; says so and stops without it.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use urdf_tool::packages::PackageResolver;
use urdf_tool::xacro::{self, XacroOptions};

const RUNS: usize = 21;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

struct Case {
    dir: PathBuf,
    top: PathBuf,
    args: Vec<(String, String)>,
    packages: Vec<PathBuf>,
}

fn case(root: &Path, name: &str) -> Case {
    let dir = root.join(name);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("case.json")).unwrap()).unwrap();
    Case {
        top: dir.join(json["top"].as_str().unwrap()),
        args: json["args"]
            .as_object()
            .unwrap()
            .iter()
            .map(|(k, v)| (k.clone(), v.as_str().unwrap().to_string()))
            .collect(),
        packages: json["packages"]
            .as_object()
            .unwrap()
            .values()
            .map(|v| dir.join(v.as_str().unwrap()))
            .collect(),
        dir,
    }
}

fn in_process(c: &Case) -> (f64, usize, usize) {
    let options = XacroOptions {
        args: c.args.clone(),
        packages: PackageResolver::new(&c.packages, false),
        ..XacroOptions::default()
    };
    let mut times = Vec::new();
    let mut sizes = (0, 0);
    for _ in 0..RUNS {
        let start = Instant::now();
        let (urdf, expansion) = xacro::expand(&c.top, &options).expect("the case expands");
        times.push(start.elapsed().as_secs_f64() * 1e3);
        sizes = (urdf.text().len(), expansion.files.len());
    }
    (median(times), sizes.0, sizes.1)
}

fn process(c: &Case, command: &str) -> f64 {
    let exe = env!("CARGO_BIN_EXE_urdf-tool");
    let mut times = Vec::new();
    for _ in 0..RUNS {
        let mut cmd = Command::new(exe);
        cmd.current_dir(&c.dir).arg(command).arg(&c.top);
        for (k, v) in &c.args {
            if command == "xacro" {
                cmd.arg(format!("{k}:={v}"));
            } else {
                cmd.arg("--arg").arg(format!("{k}:={v}"));
            }
        }
        for p in &c.packages {
            cmd.arg("--package-path").arg(p);
        }
        let start = Instant::now();
        let out = cmd.output().expect("run urdf-tool");
        times.push(start.elapsed().as_secs_f64() * 1e3);
        assert!(
            out.status.code().is_some_and(|code| code <= 1),
            "{command}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    median(times)
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/xacro");
    if !root.join("cases.json").is_file() {
        eprintln!(
            "skipped: {} is absent (the shared xacro cases)",
            root.display()
        );
        return;
    }
    let ur5e = case(&root, "ur5e");
    let pr2 = case(&root, "pr2");
    for (name, c) in [("ur5e ur.urdf.xacro", &ur5e), ("pr2 pr2.urdf.xacro", &pr2)] {
        let (ms, bytes, files) = in_process(c);
        println!(
            "expand {name} in-process: median {ms:.2} ms ({bytes} bytes out, {files} files read)"
        );
    }
    println!(
        "urdf-tool xacro ur.urdf.xacro (whole process): median {:.2} ms",
        process(&ur5e, "xacro")
    );
    println!(
        "urdf-tool validate ur.urdf.xacro (whole process, 100-sample round trip): median {:.2} ms",
        process(&ur5e, "validate")
    );
}
