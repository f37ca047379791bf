//! The FMUs' Linux binaries: x86_64 and aarch64, both linked against glibc 2.17, and the test of
//! the aarch64 ones under qemu-user.
//!
//! A library linked on this machine (Debian 12, glibc 2.36) asks for the newest symbol versions
//! it saw (GLIBC_2.34 and later) and does not load on Ubuntu 20.04, Debian 11 or RHEL 8. zig
//! links against stubs of any glibc version, and cargo-zigbuild drives cargo with it: with the
//! target x86_64-unknown-linux-gnu.2.17 the libraries need at most GLIBC_2.17, the floor of
//! manylinux2014 (fmpy's own wheels). Both tools come from PyPI (the ziglang and cargo-zigbuild
//! packages ship their binaries) into a virtual environment of their own under target/tools/.
//! Without them (no network) the host build is packaged with a warning.
//!
//! FMI 3.0 names aarch64-linux (FMI 2.0 has no name for it), so the FMI 3.0 FMUs also carry
//! binaries/aarch64-linux, cross-built the same way. Their test (`test_aarch64`) runs the test
//! host fmuhost, cross-built for aarch64, under qemu-aarch64 against those libraries, and compares
//! its closed loops of Scenario 1 with the native run's.
//!
//! main.rs calls in: fmu(args) `platforms(args)` (`--platform linux`: both Linux machines) and
//! `build(..)` instead of the host build (aarch64 too unless `--platform linux64`); test()
//! `test_aarch64()`; `cargo xtask aarch64test` alone.

use std::fs;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use crate::win64::{cargo_artifacts, HOST_PROFILE, HOST_PROFILE_CONFIG};
use crate::{apt_install, cargo, root, run, FMU_PROFILE, R};

/// The glibc every shipped Linux library is linked against (manylinux2014's).
pub const GLIBC: &str = "2.17";
pub const X86_64: &str = "x86_64-unknown-linux-gnu";
pub const AARCH64: &str = "aarch64-unknown-linux-gnu";
/// Pinned together: cargo-zigbuild reads the flags of this zig's `zig cc`.
const PIP_PACKAGES: [&str; 2] = ["ziglang==0.13.0", "cargo-zigbuild==0.24.1"];
/// Debian's qemu-aarch64 and the aarch64 glibc and libgcc_s it loads fmuhost with.
const QEMU: &str = "/usr/bin/qemu-aarch64-static";
const SYSROOT: &str = "/usr/aarch64-linux-gnu";
const ARM_PACKAGES: [&str; 3] = ["qemu-user-static", "libc6-arm64-cross", "libgcc-s1-arm64-cross"];

/// `--platform linux` (x86_64 and aarch64 Linux, no win64) is passed on to win64's option parser
/// as `--platform linux64`; returns the arguments for it and whether aarch64 is built (not with
/// `--platform linux64`, which is for quick work).
pub fn platforms(args: &[String]) -> (Vec<String>, bool) {
    let mut arm = true;
    let mut out = vec![];
    let mut it = args.iter().peekable();
    while let Some(a) = it.next() {
        let value = if a == "--platform" { it.peek().map(|v| v.as_str()) } else { a.strip_prefix("--platform=") };
        arm &= value != Some("linux64");
        match value {
            Some("linux") if a == "--platform" => {
                it.next();
                out.extend(["--platform".to_string(), "linux64".to_string()]);
            }
            Some("linux") => out.push("--platform=linux64".into()),
            _ => out.push(a.clone()),
        }
    }
    (out, arm)
}

/// cargo-zigbuild and the python whose ziglang package it runs.
pub struct Zig {
    zigbuild: PathBuf,
    python: PathBuf,
}

fn tools_dir() -> PathBuf {
    root().join("target/tools/zig")
}

/// The virtual environment with ziglang and cargo-zigbuild, made or updated when its stamp does
/// not name the pinned versions.
fn install_zig() -> R<Zig> {
    let venv = tools_dir();
    let (python, zigbuild) = (venv.join("bin/python"), venv.join("bin/cargo-zigbuild"));
    let stamp = venv.join(".requirements");
    let want = PIP_PACKAGES.join("\n");
    let fresh = python.exists() && zigbuild.exists();
    if !(fresh && fs::read_to_string(&stamp).ok().as_deref() == Some(want.as_str())) {
        if !python.exists() && run(Command::new("python3").args(["-m", "venv"]).arg(&venv)).is_err() {
            let _ = fs::remove_dir_all(&venv);
            apt_install(&["python3-venv"])?;
            run(Command::new("python3").args(["-m", "venv"]).arg(&venv))?;
        }
        run(Command::new(&python)
            .args(["-m", "pip", "install", "-q", "--disable-pip-version-check", "--retries", "2", "--timeout", "30"])
            .args(PIP_PACKAGES))?;
        fs::write(&stamp, want).map_err(|e| e.to_string())?;
    }
    Ok(Zig { zigbuild, python })
}

fn have_rust_target(target: &str) -> bool {
    let out = Command::new("rustc").args(["--print", "target-libdir", "--target", target]).output();
    let Ok(out) = out else { return false };
    let dir = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    fs::read_dir(dir).into_iter().flatten().flatten().any(|e| e.file_name().to_string_lossy().starts_with("libstd-"))
}

fn ensure_rust_target(target: &str) -> R {
    if have_rust_target(target) {
        return Ok(());
    }
    run(Command::new("rustup").args(["target", "add", target]))
        .map_err(|e| format!("{e}\nInstall it by hand: rustup target add {target}"))
}

/// zig and cargo-zigbuild, installed where missing; None (with a warning saying what is lost)
/// when they cannot be installed, so that a machine without the network still packages FMUs.
pub fn zig() -> Option<Zig> {
    match install_zig() {
        Ok(z) => Some(z),
        Err(e) => {
            eprintln!(
                "xtask: WARNING: zig could not be installed ({e}).\nxtask: WARNING: the Linux binaries are the \
                 host build: they need this machine's glibc (not {GLIBC}), and the FMI 3.0 FMUs carry no \
                 aarch64-linux binaries."
            );
            None
        }
    }
}

/// `cargo zigbuild --target <target>.2.17`. zig reports its library folder relative to the
/// working directory when it lies below it, and cargo-zigbuild hands that relative path to
/// bindgen (fmi-sys), which runs elsewhere: so cargo runs from an empty folder of its own beside
/// the zig install, never above it (a checkout under /tmp made /tmp such an ancestor).
fn zigbuild(zig: &Zig, targets: &[&str], target_dir: &Path) -> Command {
    let mut c = Command::new(&zig.zigbuild);
    let cwd = target_dir.join("tools/zig-run");
    let _ = std::fs::create_dir_all(&cwd);
    c.current_dir(cwd).env("CARGO_ZIGBUILD_PYTHON_PATH", &zig.python);
    if let Ok(cargo) = std::env::var("CARGO") {
        c.env("CARGO", cargo);
    }
    c.arg("zigbuild").arg("--manifest-path").arg(root().join("Cargo.toml"));
    for t in targets {
        c.args(["--target", &format!("{t}.{GLIBC}")]);
    }
    c.arg("--message-format=json-render-diagnostics");
    c.arg("--target-dir").arg(target_dir);
    c
}

/// Builds the packages for Linux against glibc 2.17: their libraries for x86_64 and (with `arm`)
/// aarch64 in one cargo build, so that the two fat-LTO links of each library run side by side,
/// then the describe binaries for x86_64. Returns the folder of the x86_64 FMU_PROFILE build and
/// the aarch64 files `libs` names (e.g. libquadftc.so) in the same order. With no zig: the host
/// build's folder, and no aarch64.
pub fn build(
    zig: Option<&Zig>,
    pkgs: &[&str],
    libs: &[&str],
    arm: bool,
    target_dir: &Path,
) -> R<(PathBuf, Vec<PathBuf>)> {
    let t0 = Instant::now();
    let p = || pkgs.iter().flat_map(|p| ["-p", p]);
    let Some(zig) = zig else {
        let mut c = cargo();
        c.args(["build", "--profile", FMU_PROFILE, "--target-dir"]).arg(target_dir);
        run(c.args(p()))?;
        return Ok((target_dir.join(FMU_PROFILE), vec![]));
    };
    let targets: &[&str] = if arm { &[X86_64, AARCH64] } else { &[X86_64] };
    if arm {
        ensure_rust_target(AARCH64)?;
    }
    let mut c = zigbuild(zig, targets, target_dir);
    let built = cargo_artifacts({
        c.args(["--profile", FMU_PROFILE, "--lib"]).args(p());
        c
    })?;
    let mut bins = zigbuild(zig, &[X86_64], target_dir);
    cargo_artifacts({
        bins.args(["--profile", FMU_PROFILE, "--bins"]).args(p());
        bins
    })?;
    let arm_dir = target_dir.join(AARCH64).join(FMU_PROFILE);
    let find = |lib: &&str| {
        built
            .iter()
            .find(|f| f.file_name().is_some_and(|n| n == *lib) && f.starts_with(&arm_dir))
            .cloned()
            .ok_or_else(|| format!("cargo built no {lib} for {AARCH64}"))
    };
    let arm_libs = if arm { libs.iter().map(find).collect::<R<Vec<_>>>()? } else { vec![] };
    eprintln!("xtask: linux build ({}) in {:.0} s", targets.join(", "), t0.elapsed().as_secs_f64());
    Ok((target_dir.join(X86_64).join(FMU_PROFILE), arm_libs))
}

fn ensure_qemu() -> R {
    let have = Path::new(QEMU).exists()
        && Path::new(SYSROOT).join("lib/ld-linux-aarch64.so.1").exists()
        && Path::new(SYSROOT).join("lib/libgcc_s.so.1").exists();
    if have {
        return Ok(());
    }
    eprintln!("xtask: installing {} for the aarch64 test", ARM_PACKAGES.join(", "));
    let mut args = vec!["--no-install-recommends"];
    args.extend(ARM_PACKAGES);
    apt_install(&args).map_err(|e| {
        format!("{e}\nInstall by hand: apt-get install --no-install-recommends {}", ARM_PACKAGES.join(" "))
    })
}

fn read_zip(path: &Path) -> R<Vec<(String, Vec<u8>)>> {
    let f = fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipArchive::new(f).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut entries = vec![];
    for i in 0..zip.len() {
        let mut e = zip.by_index(i).map_err(|e| e.to_string())?;
        let mut buf = vec![];
        e.read_to_end(&mut buf).map_err(|e| e.to_string())?;
        entries.push((e.name().to_string(), buf));
    }
    Ok(entries)
}

/// `<dir>/<id>.fmu` for fmuhost (an FMI 2.0 importer): the FMI 2.0 FMU's files with, in place
/// of its binaries, the FMI 3.0 FMU's binaries/aarch64-linux/<id>.so, byte for byte. The
/// library exports the fmi2 functions too, and the importer, built for aarch64, looks for it in
/// binaries/linux64 (FMI 2.0 has no aarch64 folder; tools use linux64 by convention).
fn stage_aarch64_fmu(fmu_dir: &Path, id: &str, dir: &Path) -> R {
    let arm = format!("binaries/aarch64-linux/{id}.so");
    let fmi3 = read_zip(&fmu_dir.join(format!("fmi3/{id}.fmu")))?;
    let so = fmi3
        .into_iter()
        .find(|(n, _)| *n == arm)
        .ok_or_else(|| format!("fmi3/{id}.fmu has no {arm} (run `cargo xtask fmu` for all platforms, with zig)"))?;
    let path = dir.join(format!("{id}.fmu"));
    let mut zip = zip::ZipWriter::new(fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?);
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let files = read_zip(&fmu_dir.join(format!("{id}.fmu")))?.into_iter().filter(|(n, _)| !n.starts_with("binaries/"));
    for (name, data) in files.chain([(format!("binaries/linux64/{id}.so"), so.1)]) {
        zip.start_file(name, opts).map_err(|e| e.to_string())?;
        zip.write_all(&data).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}

/// The aarch64 test, after `cargo xtask fmu` (all platforms): fmuhost built natively runs its
/// checks against binaries/linux64 of target/fmu, cross-built for aarch64 under qemu against the
/// FMI 3.0 FMUs' binaries/aarch64-linux, and the two runs' closed loops of Scenario 1 must agree
/// (fmuhost compare: positions within 1e-9 m, the discrete outputs equal).
pub fn test_aarch64() -> R {
    let t0 = Instant::now();
    let zig = install_zig().map_err(|e| format!("the aarch64 test needs zig: {e}"))?;
    ensure_rust_target(AARCH64)?;
    ensure_qemu()?;
    let host = crate::host_tool("fmuhost", "fmuhost")?;
    let mut cross = zigbuild(&zig, &[AARCH64], &root().join("target"));
    cross.args(HOST_PROFILE_CONFIG.iter().flat_map(|kv| ["--config", kv]));
    cross.args(["--profile", HOST_PROFILE, "-p", "fmuhost", "--bin", "fmuhost"]);
    let cross = cargo_artifacts(cross)?;
    let exe = |files: Vec<PathBuf>| {
        files.into_iter().find(|f| f.file_name().is_some_and(|n| n == "fmuhost")).ok_or("cargo built no fmuhost")
    };
    let arm_exe = exe(cross)?;
    let out = root().join("target/aarch64-test");
    let _ = fs::remove_dir_all(&out);
    let fmus = out.join("fmu");
    fs::create_dir_all(&fmus).map_err(|e| e.to_string())?;
    for id in ["quadftc", "quadplant", "fmi2testmodel"] {
        stage_aarch64_fmu(&root().join("target/fmu"), id, &fmus)?;
    }
    let built = t0.elapsed();
    let (x86, arm) = (out.join("x86_64"), out.join("aarch64"));
    run(Command::new(&host).current_dir(root()).arg("run").arg("target/fmu").arg(&x86))?;
    let t1 = Instant::now();
    run(Command::new(QEMU)
        .env("QEMU_LD_PREFIX", SYSROOT)
        .current_dir(root())
        .arg(&arm_exe)
        .arg("run")
        .arg(&fmus)
        .arg(&arm))?;
    let under_qemu = t1.elapsed();
    run(Command::new(&host).current_dir(root()).arg("compare").arg(&x86).arg(&arm))?;
    eprintln!(
        "xtask: aarch64 test passed in {:.0} s (tools and builds {:.0} s, the checks under qemu {:.0} s)",
        t0.elapsed().as_secs_f64(),
        built.as_secs_f64(),
        under_qemu.as_secs_f64()
    );
    Ok(())
}

/// A stripped copy of an aarch64 library in `<dir>/aarch64-linux/` (the x86_64 copy of the same
/// name is in `dir`), keeping what relocations need as for x86_64. Debian's strip reads only x86
/// files; rustc's own llvm-objcopy (rust-objcopy, in every toolchain) reads every target's.
pub fn stripped(src: &Path, dir: &Path) -> R<PathBuf> {
    let dir = dir.join("aarch64-linux");
    fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let dst = dir.join(src.file_name().ok_or_else(|| format!("{}: no file name", src.display()))?);
    let out = Command::new("rustc").args(["--print", "sysroot"]).output().map_err(|e| e.to_string())?;
    let sysroot = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    let objcopy = sysroot.join("lib/rustlib").join(X86_64).join("bin/rust-objcopy");
    // It finds rustc's libLLVM only through the library path.
    let mut c = Command::new(objcopy);
    c.env("LD_LIBRARY_PATH", sysroot.join("lib"));
    run(c.arg("--strip-unneeded").arg(src).arg(&dst))?;
    Ok(dst)
}

#[cfg(test)]
mod tests {
    use super::platforms;

    #[test]
    fn platform_linux_is_both_linux_machines_without_win64() {
        let args = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(platforms(&args(&[])), (args(&[]), true));
        assert_eq!(platforms(&args(&["--platform", "all"])), (args(&["--platform", "all"]), true));
        assert_eq!(platforms(&args(&["--platform", "linux"])), (args(&["--platform", "linux64"]), true));
        assert_eq!(platforms(&args(&["--platform=linux"])), (args(&["--platform=linux64"]), true));
        assert_eq!(platforms(&args(&["--platform", "linux64"])), (args(&["--platform", "linux64"]), false));
        assert_eq!(platforms(&args(&["--platform=linux64"])), (args(&["--platform=linux64"]), false));
        assert_eq!(platforms(&args(&["--platform"])), (args(&["--platform"]), true));
    }
}
