//! Project tasks: `cargo xtask fmu [--platform linux64|linux|all] | dist | xml | test | demo [experiment..] |
//! bench`.
//!
//! Everything a fresh Debian machine with only the Rust toolchain and python3 lacks is installed
//! from here: libclang (for fmi-sys's bindgen) through apt-get, and a Python virtual environment
//! (.venv) with the Python package python/ (quadftc_sim) and its dependencies.

use std::fs;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

mod dist;
mod fmi3;
mod linux;
mod results;
mod win64;

type R<T = ()> = Result<T, String>;

/// (package, cdylib file, modelIdentifier): each FMU crate also has a `<id>-describe` binary
/// that writes its modelDescription.xml and documentation.
const FMUS: &[(&str, &str, &str)] = &[
    ("quadftc", "libquadftc.so", "quadftc"),
    ("quadplant", "libquadplant.so", "quadplant"),
    ("fmi2-testmodel", "libfmi2_testmodel.so", "fmi2testmodel"),
];

/// Set by `cargo xtask test` for the tests it runs: the FMUs in target/fmu were just packaged.
const FMUS_READY: &str = "QUADFTC_FMUS_READY";

/// The cargo profile of the FMUs' binaries ([profile.fmu-release] in Cargo.toml: the release
/// profile with fat LTO and one codegen unit, which makes them smaller).
pub const FMU_PROFILE: &str = "fmu-release";

/// Set by `cargo xtask test` once its `cargo test --release --workspace --no-run` has built the
/// host tools (quadsim, fmuhost: both packages have integration tests) with the workspace's
/// features: [`host_tool`] then takes them as built. Built alone (`-p quadsim`), a tool resolves
/// fewer features (no dev-dependency's) and cargo builds every dependency again, two minutes here.
static WORKSPACE_BUILT: AtomicBool = AtomicBool::new(false);

/// The host release binary `bin` of package `pkg` in target/release: built with `cargo build
/// --release -p pkg`, or the one the workspace's test build made.
pub(crate) fn host_tool(pkg: &str, bin: &str) -> R<PathBuf> {
    if !WORKSPACE_BUILT.load(Ordering::Relaxed) {
        run(cargo()
            .args(["build", "--quiet", "--release", "--target-dir"])
            .arg(fmu_target())
            .args(["-p", pkg, "--bin", bin]))?;
    }
    Ok(fmu_target().join("release").join(bin))
}

/// Where the packaged build goes: the workspace's target dir.
fn fmu_target() -> PathBuf {
    root().join("target")
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn run(cmd: &mut Command) -> R {
    eprintln!("xtask: running {cmd:?}");
    let st = cmd.status().map_err(|e| format!("cannot start {cmd:?}: {e}"))?;
    if st.success() {
        Ok(())
    } else {
        Err(format!("{cmd:?} failed with {st}"))
    }
}

fn cargo() -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.current_dir(root());
    c
}

/// True for the file names clang-sys (bindgen's loader) accepts as libclang: `libclang.so`,
/// `libclang.so.N`, `libclang-N.so` and `libclang-N.so.M`, but not `libclang-cpp.so.N`, the C++
/// library the base image ships, which bindgen cannot use.
fn is_libclang_name(name: &str) -> bool {
    let Some(i) = name.find(".so") else { return false };
    let (stem, ver) = (&name[..i], &name[i + 3..]);
    let numbers =
        |s: &str| !s.is_empty() && s.split('.').all(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()));
    let stem_ok = stem == "libclang" || stem.strip_prefix("libclang-").is_some_and(numbers);
    stem_ok && (ver.is_empty() || ver.strip_prefix('.').is_some_and(numbers))
}

fn dir_has_libclang(dir: &Path) -> bool {
    fs::read_dir(dir).map(|d| d.flatten().any(|e| is_libclang_name(&e.file_name().to_string_lossy()))).unwrap_or(false)
}

/// Finds libclang where clang-sys looks for it: LIBCLANG_PATH (a directory or the file), the
/// ldconfig cache, and the usual LLVM directories.
fn have_libclang() -> bool {
    if let Some(p) = std::env::var_os("LIBCLANG_PATH") {
        let p = PathBuf::from(p);
        return if p.is_dir() { dir_has_libclang(&p) } else { p.exists() };
    }
    let ldconfig = Command::new("ldconfig").arg("-p").output();
    let cached = ldconfig.map(|o| {
        String::from_utf8_lossy(&o.stdout).lines().any(|l| l.split_whitespace().next().is_some_and(is_libclang_name))
    });
    if cached.unwrap_or(false) {
        return true;
    }
    let llvm_dirs = fs::read_dir("/usr/lib")
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("llvm-"));
    let mut dirs: Vec<PathBuf> = llvm_dirs.map(|e| e.path().join("lib")).collect();
    dirs.extend(["/usr/lib/x86_64-linux-gnu", "/usr/lib", "/usr/local/lib"].map(PathBuf::from));
    dirs.iter().any(|d| dir_has_libclang(d))
}

fn is_root() -> bool {
    Command::new("id").arg("-u").output().map(|o| String::from_utf8_lossy(&o.stdout).trim() == "0").unwrap_or(false)
}

fn apt_install(pkgs: &[&str]) -> R {
    // One apt-get at a time: `cargo xtask test` makes the Python environment beside the builds,
    // and two dpkg runs would fail on dpkg's lock.
    static APT: Mutex<()> = Mutex::new(());
    let _one = APT.lock().unwrap_or_else(|e| e.into_inner());
    let sudo: &[&str] = if is_root() { &[] } else { &["sudo"] };
    let mut upd = Command::new(sudo.first().copied().unwrap_or("apt-get"));
    if !sudo.is_empty() {
        upd.arg("apt-get");
    }
    upd.args(["update", "-qq"]);
    run(&mut upd)?;
    let mut inst = Command::new(sudo.first().copied().unwrap_or("apt-get"));
    if !sudo.is_empty() {
        inst.arg("apt-get");
    }
    inst.env("DEBIAN_FRONTEND", "noninteractive").args(["install", "-y", "-qq"]).args(pkgs);
    run(&mut inst)
}

/// System packages the build needs (libclang for bindgen in fmi-sys).
fn ensure_system_deps() -> R {
    if have_libclang() {
        return Ok(());
    }
    eprintln!(
        "xtask: libclang not found (fmi-sys generates the FMI 2.0 bindings with bindgen); installing libclang-dev"
    );
    apt_install(&["libclang-dev"])
        .map_err(|e| format!("{e}\nInstall libclang by hand: apt-get install libclang-dev (or set LIBCLANG_PATH)"))
}

/// The Python virtual environment with the package python/ (editable, with its dev and studies
/// extras: pytest, libcosimpy, CasADi, so that `cargo xtask test` runs every test); returns its
/// python.
fn ensure_venv() -> R<PathBuf> {
    let venv = root().join(".venv");
    let py = venv.join("bin/python");
    let read = |p: &Path| fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()));
    let constraints = root().join("python/constraints.txt");
    let want = read(&root().join("python/pyproject.toml"))? + &read(&constraints)?;
    let stamp = venv.join(".requirements");
    if py.exists() && fs::read_to_string(&stamp).ok().as_deref() == Some(want.as_str()) {
        return Ok(py);
    }
    if !py.exists() {
        let made = run(Command::new("python3").args(["-m", "venv"]).arg(&venv));
        if made.is_err() {
            eprintln!("xtask: python3 -m venv failed; installing python3-venv");
            let _ = fs::remove_dir_all(&venv);
            apt_install(&["python3-venv"])?;
            run(Command::new("python3").args(["-m", "venv"]).arg(&venv))?;
        }
    }
    let pip = || {
        let mut c = Command::new(&py);
        c.args(["-m", "pip", "install", "-q", "--disable-pip-version-check", "-e"])
            .arg(root().join("python[dev,studies]"));
        c
    };
    // The tested versions (python/constraints.txt); where pip cannot install them (another
    // Python or platform without their wheels), within python/pyproject.toml's ranges.
    if run(pip().arg("-c").arg(&constraints)).is_err() {
        eprintln!(
            "xtask: warning: pip could not install the versions of {}; installing within \
             python/pyproject.toml's ranges instead (the tests may then meet other releases)",
            constraints.display()
        );
        run(&mut pip())?;
    }
    fs::write(&stamp, want).map_err(|e| e.to_string())?;
    Ok(py)
}

/// Runs `build` while [`ensure_venv`] makes the Python environment in a thread of its own (pip
/// downloads and unpacks, with little CPU, beside the compiler); returns its python once both
/// are done.
fn beside_venv(build: impl FnOnce() -> R) -> R<PathBuf> {
    let venv = std::thread::spawn(ensure_venv);
    let built = build();
    let py = venv.join().map_err(|_| "making the Python environment panicked")?;
    built?;
    py
}

fn add_file(zip: &mut zip::ZipWriter<fs::File>, name: &str, path: &Path) -> R {
    // Level 9 (of deflate's 9; 6 by default) takes another 0.5 % off the libraries.
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .compression_level(Some(9))
        .unix_permissions(0o644);
    zip.start_file(name, opts).map_err(|e| e.to_string())?;
    let mut buf = Vec::new();
    fs::File::open(path).and_then(|mut f| f.read_to_end(&mut buf)).map_err(|e| format!("{}: {e}", path.display()))?;
    zip.write_all(&buf).map_err(|e| e.to_string())
}

/// The project's license files, packaged in every FMU (FMI 2.0: documentation/licenses/, FMI 3.0:
/// licenses/) with the entry point both standards name, license.txt.
pub const LICENSES: [&str; 2] = ["LICENSE-MIT", "LICENSE-APACHE"];
const LICENSE_ENTRY: &str = "This FMU is licensed under either of the Apache License, Version 2.0 \
(LICENSE-APACHE) or the MIT license (LICENSE-MIT), at your option.\n";

/// `dir`/license.txt and the license files into the zip; the entry point is written to `stage`.
fn add_licenses(zip: &mut zip::ZipWriter<fs::File>, dir: &str, stage: &Path) -> R {
    let entry = stage.join("license.txt");
    fs::write(&entry, LICENSE_ENTRY).map_err(|e| format!("{}: {e}", entry.display()))?;
    add_file(zip, &format!("{dir}/license.txt"), &entry)?;
    for name in LICENSES {
        add_file(zip, &format!("{dir}/{name}"), &root().join(name))?;
    }
    Ok(())
}

/// The figure documentation/index.html shows (docs/quickstart.png, drawn by the README's quick
/// start); the FMU crates' DOC_HTML names it.
const DOC_FIGURE: &str = "docs/quickstart.png";

/// What GUI tools show beside the model description: the icon fmu/<id>/model.png (committed,
/// scripts/make_icons.py), zipped under each of `icon_names`, and the documentation's figure;
/// nothing for a model without an icon (the test model).
fn add_gui_files(zip: &mut zip::ZipWriter<fs::File>, id: &str, icon_names: &[&str]) -> R {
    let icon = root().join("fmu").join(id).join("model.png");
    if !icon.exists() {
        return Ok(());
    }
    for name in icon_names {
        add_file(zip, name, &icon)?;
    }
    add_file(zip, "documentation/quickstart.png", &root().join(DOC_FIGURE))
}

/// Builds the binaries (FMU_PROFILE) and writes target/fmu/<modelIdentifier>.fmu for the platforms
/// asked for (`--platform linux64` or `linux`; linux64, aarch64 and win64 by default).
pub fn fmu(args: &[String]) -> R {
    let (args, arm) = linux::platforms(args);
    let win = win64::wants_win64(&args)?;
    ensure_system_deps()?;
    let out = root().join("target/fmu");
    let stage = out.join("stage");
    let _ = fs::remove_dir_all(&stage);
    fs::create_dir_all(&stage).map_err(|e| e.to_string())?;
    // Linux: glibc 2.17 with zig (the host build without it); aarch64 unless --platform linux64.
    let zig = linux::zig();
    let (crates, libs): (Vec<_>, Vec<_>) = FMUS.iter().map(|f| (f.0, f.1)).unzip();
    let (rel, arm) = linux::build(zig.as_ref(), &crates, &libs, arm, &fmu_target())?;
    // The same packages cross-built, one DLL each (none with --platform linux64).
    let dlls = if win { win64::build_dlls(&crates, &fmu_target())? } else { vec![] };
    for (i, (_, so, id)) in FMUS.iter().enumerate() {
        run(Command::new(rel.join(format!("{id}-describe"))).arg(&stage))?;
        let path = out.join(format!("{id}.fmu"));
        let f = fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut zip = zip::ZipWriter::new(f);
        let s = stage.join(id);
        add_file(&mut zip, "modelDescription.xml", &s.join("modelDescription.xml"))?;
        add_file(&mut zip, "documentation/index.html", &s.join("documentation/index.html"))?;
        add_gui_files(&mut zip, id, &["model.png"])?;
        add_licenses(&mut zip, "documentation/licenses", &stage)?;
        // The shipped binaries stripped; target/ keeps the debug information.
        let so = win64::stripped(&rel.join(so), &s)?;
        add_file(&mut zip, &format!("binaries/linux64/{id}.so"), &so)?;
        let dll = match dlls.get(i) {
            Some(dll) => Some(win64::stripped(dll, &s)?),
            None => None,
        };
        if let Some(dll) = &dll {
            add_file(&mut zip, &format!("binaries/win64/{id}.dll"), dll)?;
        }
        zip.finish().map_err(|e| e.to_string())?;
        eprintln!("xtask: wrote {}", path.display());
        let arm = arm.get(i).map(|so| linux::stripped(so, &s)).transpose()?;
        fmi3::package(&out, &stage, id, &so, arm.as_deref(), dll.as_deref())?;
    }
    ssp(&out)
}

/// target/fmu/quad_system.ssp (SSP 1.0: SystemStructure.ssd, parameter sets, both FMUs) and
/// target/fmu/OspSystemStructure.xml (libcosim; its sources are the .fmu files beside it).
fn ssp(out: &Path) -> R {
    let stage = out.join("stage/ssp");
    let _ = fs::remove_dir_all(&stage);
    let mut gen = Command::new(host_tool("quadsim", "quadsim")?);
    gen.current_dir(root()).args(["ssp", "--catalog", "experiments", "--fmu-dir"]).arg(out);
    run(gen.arg(&stage).arg(out.join("OspSystemStructure.xml")))?;
    let path = out.join("quad_system.ssp");
    let f = fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(f);
    add_file(&mut zip, "SystemStructure.ssd", &stage.join("SystemStructure.ssd"))?;
    let mut ssv: Vec<_> =
        fs::read_dir(stage.join("resources")).map_err(|e| e.to_string())?.flatten().map(|e| e.path()).collect();
    ssv.sort();
    for p in ssv {
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        add_file(&mut zip, &format!("resources/{name}"), &p)?;
    }
    for id in ["quadftc", "quadplant"] {
        add_file(&mut zip, &format!("resources/{id}.fmu"), &out.join(format!("{id}.fmu")))?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    eprintln!("xtask: wrote {} and {}", path.display(), out.join("OspSystemStructure.xml").display());
    Ok(())
}

fn test(extra: &[String]) -> R {
    // The tests and the host tools first, in one build with the workspace's features (fmi-sys
    // needs libclang); the FMUs' packaging and the checks below then run those tools as built.
    ensure_system_deps()?;
    let py = beside_venv(|| {
        run(cargo().args(["test", "--release", "--no-run", "--workspace", "--target-dir"]).arg(fmu_target()))?;
        WORKSPACE_BUILT.store(true, Ordering::Relaxed);
        fmu(&[])
    })?;
    run(cargo().args(["test", "--release", "--workspace", "--target-dir"]).arg(fmu_target()).env(FMUS_READY, "1"))?;
    // The wine tests (after the unit tests, which check the packaged DLLs), then qemu's.
    win64::test()?;
    linux::test_aarch64()?;
    // The pytest suite compares fmpy with the native driver's CLI (target/release/quadsim).
    let mut pytest = Command::new(&py);
    pytest.current_dir(root()).args(["-m", "pytest", "tests", "-q", "-n", "2", "-p", "no:cacheprovider"]).args(extra);
    run(&mut pytest)
}

fn demo(args: &[String]) -> R {
    let py = beside_venv(|| fmu(&[]))?;
    let quadsim = host_tool("quadsim", "quadsim")?;
    let out = root().join("target/demo");
    fs::create_dir_all(&out).map_err(|e| e.to_string())?;
    // The experiments through the native driver (progress on stderr, the table on stdout).
    let table = Command::new(quadsim)
        .current_dir(root())
        .args(["--fmu-dir", "target/fmu", "--out", "target/demo"])
        .args(args)
        .stderr(std::process::Stdio::inherit())
        .output()
        .map_err(|e| format!("cannot run quadsim: {e}"))?;
    let text = String::from_utf8_lossy(&table.stdout).to_string();
    println!("{text}");
    fs::write(out.join("summary.md"), &text).map_err(|e| e.to_string())?;
    if !table.status.success() {
        return Err("an experiment failed (see above)".into());
    }
    run(Command::new(&py).current_dir(root()).args(["-m", "quadftc_sim.figures"]).arg(&out))?;
    eprintln!("xtask: CSV, figures and summary.md in {}", out.display());
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let r = match args.first().map(String::as_str) {
        Some("fmu") => fmu(&args[1..]),
        Some("dist") => dist::dist(&args[1..]), // target/dist/quadftc-<version>.zip, after the FMUs
        // The FMU crates' tests compare the generated XML with the committed copy; this rewrites it.
        Some("xml") => ensure_system_deps().and_then(|_| {
            let mut t = cargo();
            t.env("QUADFTC_UPDATE_XML", "1").args(["test", "--release", "-p", "quadftc", "-p", "quadplant"]);
            run(t.arg("committed_model_description"))
        }),
        Some("test") => test(&args[1..]),
        Some("wintest") => win64::test(), // win64 hook: the wine tests alone, after `cargo xtask fmu`
        Some("aarch64test") => linux::test_aarch64(), // the qemu test alone, after `cargo xtask fmu`
        Some("demo") => demo(&args[1..]),
        Some("campaign") => beside_venv(|| fmu(&[])).and_then(|py| {
            run(Command::new(py).current_dir(root()).args(["-m", "quadftc_sim.campaign"]).args(&args[1..]))
        }),
        Some("bench") => fmu(&[])
            .and_then(|_| {
                run(cargo()
                    .args(["bench", "-p", "quadftc", "-p", "quadsim", "-p", "quadplant"])
                    .args(["--bench", "tick", "--bench", "step", "--bench", "model_exchange", "--"])
                    .args(&args[1..]))
            })
            .and_then(|_| {
                run(Command::new("python3").current_dir(root()).args(["benchmarks/table.py", "target/criterion"]))
            }),
        Some("results") => results::results(), // docs/results.md from what the tasks above left in target/
        _ => Err("usage: cargo xtask fmu [--platform linux64|linux|all] | dist [--platform ..] | xml | \
            test [pytest args] | wintest | aarch64test | demo [experiment..] | bench | campaign [--healthy] [--runs N --seed S ..] \
            | results"
            .into()),
    };
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: error: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::is_libclang_name;

    #[test]
    fn libclang_names_as_clang_sys_accepts_them() {
        for ok in ["libclang.so", "libclang.so.1", "libclang-14.so", "libclang-14.so.1", "libclang-14.0.6.so.14.0"] {
            assert!(is_libclang_name(ok), "{ok}");
        }
        for bad in ["libclang-cpp.so.14", "libclang-cpp.so", "libclangBasic.a", "libclang.a", "libclang.so.x"] {
            assert!(!is_libclang_name(bad), "{bad}");
        }
    }
}
