//! The FMUs' win64 binaries and their test under wine.
//!
//! The FMU crates are cross-built for x86_64-pc-windows-gnu: the target's standard library comes
//! from rustup, the C compiler and linker (fmi-sys compiles a small C helper) from Debian's
//! gcc-mingw-w64-x86-64. The DLLs link mingw's support libraries statically and import only
//! system DLLs (msvcrt, kernel32, ...). The test host wintest/ (package fmuhost) is cross-built
//! the same way and run under Debian's wine64; the same host built natively runs the same checks
//! against binaries/linux64, and the two runs' closed loops are compared. Whatever is missing is installed here, and a
//! second call finds it installed.
//!
//! main.rs calls in (kept to a few lines so that a restructure of main.rs can re-apply them):
//! - fmu(args): `wants_win64(args)` (`--platform linux64` skips win64), `build_dlls(..)`, and
//!   `stripped(..)` for the binaries of both platforms as they go into the zip;
//! - test(): `test()` after the FMUs are built; `cargo xtask wintest` calls it alone.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::{apt_install, cargo, root, run, R};

pub const TARGET: &str = "x86_64-pc-windows-gnu";
const MINGW_GCC: &str = "x86_64-w64-mingw32-gcc";
const MINGW_STRIP: &str = "x86_64-w64-mingw32-strip";
const MINGW_PKG: &str = "gcc-mingw-w64-x86-64";
/// The time stamp of the FMUs' DLLs (TimeDateStamp of the PE header): 1980-01-01 00:00 UTC, the
/// time of the FMUs' zip entries; SOURCE_DATE_EPOCH, if set, is taken instead.
pub const PE_TIMESTAMP: u32 = 315_532_800;
const WINE_PKG: &str = "wine64";
/// fmi-sys's bindgen for the windows-gnu target: without clang's own resource directory, libclang
/// takes mingw's mm_malloc.h, which it cannot parse.
const BINDGEN_VAR: &str = "BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu";
/// rustup's download has hung on this project's machines; a try that has not finished by then
/// is stopped and repeated.
const RUSTUP_TRIES: u32 = 3;
const RUSTUP_TIMEOUT: Duration = Duration::from_secs(300);
/// The cross-built test host needs no optimisation (the FMUs do the arithmetic; a closed loop
/// under wine takes 1.7 s instead of 1.3 s) and no debug information: this profile builds its 140
/// crates in less than half the CPU time of the release profile, which is most of what the wine
/// test adds to CI. Defined on the command line, so that Cargo.toml needs no profile of its own.
pub(crate) const HOST_PROFILE: &str = "winhost";
pub(crate) const HOST_PROFILE_CONFIG: [&str; 2] = ["profile.winhost.inherits=\"dev\"", "profile.winhost.debug=0"];

/// `--platform linux64` (Linux only, for quick work) or `--platform all` (the default): whether
/// `cargo xtask fmu` builds the win64 binaries too.
pub fn wants_win64(args: &[String]) -> R<bool> {
    let mut win = true;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let v = match a.strip_prefix("--platform=") {
            Some(v) => Some(v),
            None if a == "--platform" => it.next().map(String::as_str),
            None => return Err(format!("unknown argument {a} (cargo xtask fmu [--platform linux64|all])")),
        };
        win = match v {
            Some("linux64") => false,
            Some("all") => true,
            other => return Err(format!("--platform takes linux64 or all, not {}", other.unwrap_or("nothing"))),
        };
    }
    Ok(win)
}

fn works(program: &str, arg: &str) -> bool {
    Command::new(program).arg(arg).stdout(Stdio::null()).stderr(Stdio::null()).status().is_ok_and(|s| s.success())
}

/// The target's standard library is installed when its libdir holds libstd.
fn have_rust_target() -> bool {
    let out = Command::new("rustc").args(["--print", "target-libdir", "--target", TARGET]).output();
    let Ok(out) = out else { return false };
    let dir = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    fs::read_dir(dir).into_iter().flatten().flatten().any(|e| {
        let n = e.file_name().to_string_lossy().into_owned();
        n.starts_with("libstd-") && n.ends_with(".rlib")
    })
}

fn rustup_target_add() -> R {
    let how = format!("install it by hand: rustup target add {TARGET}");
    if !works("rustup", "--version") {
        return Err(format!("the Rust target {TARGET} is missing and rustup is not on PATH; {how}"));
    }
    for attempt in 1..=RUSTUP_TRIES {
        eprintln!("xtask: rustup target add {TARGET} (try {attempt} of {RUSTUP_TRIES}, at most {RUSTUP_TIMEOUT:?})");
        let mut child = Command::new("rustup").args(["target", "add", TARGET]).spawn().map_err(|e| e.to_string())?;
        let t0 = Instant::now();
        let status = loop {
            if let Some(st) = child.try_wait().map_err(|e| e.to_string())? {
                break Some(st);
            }
            if t0.elapsed() > RUSTUP_TIMEOUT {
                eprintln!("xtask: rustup did not finish in {RUSTUP_TIMEOUT:?}; stopping it");
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            std::thread::sleep(Duration::from_millis(200));
        };
        if status.is_some_and(|s| s.success()) && have_rust_target() {
            return Ok(());
        }
    }
    Err(format!("rustup target add {TARGET} failed {RUSTUP_TRIES} times; {how}"))
}

fn wine_dir_program(name: &str) -> Option<PathBuf> {
    // Debian's wine64 installs its programs under /usr/lib/wine, off PATH.
    if works(name, "--version") {
        return Some(PathBuf::from(name));
    }
    let p = Path::new("/usr/lib/wine").join(name);
    p.exists().then_some(p)
}

/// The Rust target, mingw-w64 and, with `wine`, wine64: whatever is missing is installed (one
/// apt-get run for both Debian packages).
fn ensure_tools(wine: bool) -> R {
    if !have_rust_target() {
        rustup_target_add()?;
    }
    let mut pkgs = vec![];
    if !works(MINGW_GCC, "--version") || !works(MINGW_STRIP, "--version") {
        pkgs.push(MINGW_PKG);
    }
    if wine && wine_dir_program("wine64").is_none() {
        pkgs.push(WINE_PKG);
    }
    if pkgs.is_empty() {
        return Ok(());
    }
    eprintln!("xtask: installing {} for the win64 binaries", pkgs.join(" and "));
    let mut args = vec!["--no-install-recommends"];
    args.extend(&pkgs);
    apt_install(&args).map_err(|e| {
        format!(
            "{e}\nInstall by hand: apt-get install --no-install-recommends {} (or build with --platform linux64)",
            pkgs.join(" ")
        )
    })
}

/// Numeric parts of a version-like name ("llvm-14", "14.0.6"), for newest-first ordering.
fn version_key(name: &str) -> Vec<u64> {
    name.split(|c: char| !c.is_ascii_digit()).filter(|s| !s.is_empty()).filter_map(|s| s.parse().ok()).collect()
}

fn newest_first(dir: &Path, prefix: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with(prefix))
        .map(|e| e.path())
        .collect();
    v.sort_by_key(|p| std::cmp::Reverse(version_key(&p.file_name().unwrap_or_default().to_string_lossy())));
    v
}

/// The resource directory (<libdir>/clang/<version>, with include/stddef.h) of the libclang
/// bindgen loads: LIBCLANG_PATH first, then the newest /usr/lib/llvm-N, as clang-sys searches.
fn clang_resource_dir() -> Option<PathBuf> {
    let mut libdirs = vec![];
    if let Some(p) = std::env::var_os("LIBCLANG_PATH").map(PathBuf::from) {
        libdirs.push(if p.is_dir() { p } else { p.parent().map(Path::to_path_buf).unwrap_or_default() });
    }
    libdirs.extend(newest_first(Path::new("/usr/lib"), "llvm-").into_iter().map(|d| d.join("lib")));
    libdirs.extend(["/usr/lib/x86_64-linux-gnu", "/usr/lib", "/usr/local/lib"].map(PathBuf::from));
    libdirs.iter().flat_map(|d| newest_first(&d.join("clang"), "")).find(|r| r.join("include/stddef.h").is_file())
}

/// `cargo build --target x86_64-pc-windows-gnu` with the bindgen flag (unless the caller set
/// it); `profile` is the FMUs' (FMU_PROFILE) or HOST_PROFILE.
fn cross_build(profile: &str) -> R<Command> {
    let mut c = cargo();
    c.args(["build", "--target", TARGET, "--message-format=json-render-diagnostics"]);
    if profile == HOST_PROFILE {
        c.args(HOST_PROFILE_CONFIG.iter().flat_map(|kv| ["--config", kv]));
    }
    c.args(["--profile", profile]);
    if std::env::var_os(BINDGEN_VAR).is_none() {
        let dir = clang_resource_dir().ok_or("no clang resource directory (<llvm>/lib/clang/<version>) found")?;
        c.env(BINDGEN_VAR, format!("-resource-dir={}", dir.display()));
    }
    Ok(c)
}

/// Runs a cargo build with JSON messages on stdout; returns the files of the artifacts (every
/// "filenames" entry and "executable").
pub(crate) fn cargo_artifacts(mut cmd: Command) -> R<Vec<PathBuf>> {
    eprintln!("xtask: running {cmd:?}");
    let out = cmd.stderr(Stdio::inherit()).output().map_err(|e| format!("cannot start {cmd:?}: {e}"))?;
    if !out.status.success() {
        return Err(format!("{cmd:?} failed with {}", out.status));
    }
    Ok(artifact_files(&String::from_utf8_lossy(&out.stdout)))
}

/// The "filenames" and "executable" paths of cargo's compiler-artifact messages (one JSON object
/// a line). The paths this project builds into need no JSON escapes, so the quoted strings are
/// the paths; a path with a quote or a backslash would not be found, and the build then stops
/// with "cargo built no ...".
fn artifact_files(json_lines: &str) -> Vec<PathBuf> {
    let mut files = vec![];
    for line in json_lines.lines().filter(|l| l.contains("\"reason\":\"compiler-artifact\"")) {
        if let Some(rest) = line.split("\"filenames\":[").nth(1) {
            let list = rest.split(']').next().unwrap_or("");
            files.extend(list.split(',').filter(|s| !s.is_empty()).map(|s| PathBuf::from(s.trim_matches('"'))));
        }
        if let Some(rest) = line.split("\"executable\":\"").nth(1) {
            files.extend(rest.split('"').next().map(PathBuf::from));
        }
    }
    files
}

/// Cross-builds the packages' cdylibs into `target_dir` in one cargo build (as for linux64: one
/// feature resolution, and the fat-LTO links run side by side), and returns the DLLs in the order
/// of `pkgs`.
pub fn build_dlls(pkgs: &[&str], target_dir: &Path) -> R<Vec<PathBuf>> {
    ensure_tools(false)?;
    let mut c = cross_build(crate::FMU_PROFILE)?;
    c.arg("--lib").args(pkgs.iter().flat_map(|p| ["-p", p])).arg("--target-dir").arg(target_dir);
    let built = cargo_artifacts(c)?;
    pkgs.iter()
        .map(|p| {
            let want = format!("{}.dll", p.replace('-', "_"));
            built
                .iter()
                .find(|f| f.file_name().is_some_and(|n| n.to_string_lossy() == want))
                .cloned()
                .ok_or_else(|| format!("cargo built no {want} for {p}"))
        })
        .collect()
}

/// A stripped copy of a built library in `dir`, for the FMU: the copy under target/ keeps its
/// debug information. PE files need mingw's strip, and --strip-all: a DLL's exports are in its
/// export table, and --strip-unneeded would leave a COFF symbol table no loader reads. An ELF
/// library keeps the symbols relocations need (--strip-unneeded, as Debian strips libraries).
pub fn stripped(src: &Path, dir: &Path) -> R<PathBuf> {
    let name = src.file_name().ok_or_else(|| format!("{}: no file name", src.display()))?;
    let dst = dir.join(name);
    let pe = src.extension().is_some_and(|e| e == "dll" || e == "exe");
    let (strip, how) = if pe { (MINGW_STRIP, "--strip-all") } else { ("strip", "--strip-unneeded") };
    let mut cmd = Command::new(strip);
    if pe && std::env::var_os("SOURCE_DATE_EPOCH").is_none() {
        // mingw's strip stamps the PE header with the time it runs: every rebuild of the same
        // code gave a DLL (and an FMU) of other bytes. Stamped with the zip entries' fixed time
        // instead, a rebuild gives the same FMU.
        cmd.env("SOURCE_DATE_EPOCH", PE_TIMESTAMP.to_string());
    }
    run(cmd.arg(how).arg("-o").arg(&dst).arg(src))?;
    Ok(dst)
}

/// Rust's std (1.78 and later) takes random numbers from ProcessPrng in bcryptprimitives.dll,
/// which wine 8.0 lacks: every Rust program exits with status 53 before main. This stand-in
/// forwards to BCryptGenRandom. It goes into the test prefix only, never into an FMU (Windows 10
/// and later have the real one).
const PRNG_STUB: &str = r#"/* bcryptprimitives.dll stand-in for wine 8.0 (written by cargo xtask: xtask/src/win64.rs) */
#include <windows.h>
#include <bcrypt.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
    while (len > 0) {
        ULONG n = len > 0x40000000 ? 0x40000000 : (ULONG)len;
        if (BCryptGenRandom(NULL, data, n, BCRYPT_USE_SYSTEM_PREFERRED_RNG) != 0) return FALSE;
        data += n;
        len -= n;
    }
    return TRUE;
}
"#;

/// A 64-bit wine prefix of the project's own (under target/), with the ProcessPrng stand-in.
pub struct Wine {
    wine: PathBuf,
    server: PathBuf,
    prefix: PathBuf,
}

impl Wine {
    pub fn setup(prefix: &Path) -> R<Wine> {
        ensure_tools(true)?;
        let wine = wine_dir_program("wine64").ok_or("wine64 not found after installing it")?;
        let server = wine_dir_program("wineserver").ok_or("wineserver not found")?;
        let w = Wine { wine, server, prefix: prefix.to_path_buf() };
        if !prefix.join("system.reg").exists() {
            fs::create_dir_all(prefix).map_err(|e| format!("{}: {e}", prefix.display()))?;
            let t0 = Instant::now();
            run(w.command(Path::new("wineboot")).arg("--init"))?;
            w.wait()?;
            eprintln!("xtask: wine prefix {} made in {:.0} s", prefix.display(), t0.elapsed().as_secs_f64());
        }
        let dll = prefix.join("drive_c/windows/system32/bcryptprimitives.dll");
        let src = prefix.join("bcryptprimitives.c");
        if !dll.exists() || fs::read_to_string(&src).ok().as_deref() != Some(PRNG_STUB) {
            fs::write(&src, PRNG_STUB).map_err(|e| e.to_string())?;
            run(Command::new(MINGW_GCC).args(["-shared", "-O2", "-s", "-o"]).arg(&dll).arg(&src).arg("-lbcrypt"))?;
        }
        Ok(w)
    }

    fn env(&self, c: &mut Command) {
        c.env("WINEPREFIX", &self.prefix)
            .env("WINEARCH", "win64")
            .env("WINEDEBUG", "-all")
            // No Mono or Gecko install dialogs: nothing here needs .NET or a browser engine.
            .env("WINEDLLOVERRIDES", "mscoree,mshtml=");
    }

    /// `wine64 <program>` in this prefix.
    pub fn command(&self, program: &Path) -> Command {
        let mut c = Command::new(&self.wine);
        self.env(&mut c);
        c.arg(program);
        c
    }

    /// Waits until this prefix's wineserver has exited (it lingers a few seconds after its last
    /// program), so that nothing of the test keeps running.
    pub fn wait(&self) -> R {
        let mut c = Command::new(&self.server);
        self.env(&mut c);
        run(c.arg("-w"))
    }
}

/// The win64 test, after `cargo xtask fmu` (both platforms): fmuhost built natively runs its
/// checks against binaries/linux64, cross-built under wine against binaries/win64 of the same
/// .fmu files, and the closed loops of the two runs must agree (fmuhost compare).
pub fn test() -> R {
    let t0 = Instant::now();
    ensure_tools(true)?;
    let host = crate::host_tool("fmuhost", "fmuhost")?;
    let mut c = cross_build(HOST_PROFILE)?;
    c.args(["-p", "fmuhost"]);
    let cross = cargo_artifacts(c)?;
    let exe = |files: Vec<PathBuf>, name: &str| {
        files.into_iter().find(|f| f.file_name().is_some_and(|n| n == name)).ok_or(format!("cargo built no {name}"))
    };
    let host_exe = exe(cross, "fmuhost.exe")?;
    let wine = Wine::setup(&root().join("target/wine64"))?;
    let built = t0.elapsed();
    // Not target/<profile>: cargo keeps that profile's build scripts and proc macros there.
    let out = Path::new("target/win64-test");
    let _ = fs::remove_dir_all(root().join(out));
    let (linux, win) = (out.join("linux64"), out.join("win64"));
    run(Command::new(&host).current_dir(root()).arg("run").arg("target/fmu").arg(&linux))?;
    let t1 = Instant::now();
    let r = run(wine.command(&host_exe).current_dir(root()).arg("run").arg("target/fmu").arg(&win));
    let under_wine = t1.elapsed();
    wine.wait()?;
    r?;
    run(Command::new(&host).current_dir(root()).arg("compare").arg(&linux).arg(&win))?;
    eprintln!(
        "xtask: win64 test passed in {:.0} s (tools and builds {:.0} s, the checks under wine {:.0} s)",
        t0.elapsed().as_secs_f64(),
        built.as_secs_f64(),
        under_wine.as_secs_f64()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn platform_option() {
        let args = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(wants_win64(&args(&[])), Ok(true));
        assert_eq!(wants_win64(&args(&["--platform", "all"])), Ok(true));
        assert_eq!(wants_win64(&args(&["--platform", "linux64"])), Ok(false));
        assert_eq!(wants_win64(&args(&["--platform=linux64"])), Ok(false));
        assert!(wants_win64(&args(&["--platform", "win32"])).is_err());
        assert!(wants_win64(&args(&["--platform"])).is_err());
        assert!(wants_win64(&args(&["--release"])).is_err());
    }

    #[test]
    fn artifacts_from_cargo_messages() {
        let out = concat!(
            r#"{"reason":"compiler-artifact","package_id":"path+file:///w#quadftc@0.1.0","#,
            r#""target":{"kind":["cdylib","rlib"],"name":"quadftc"},"filenames":["/w/target/x/release/quadftc.dll","#,
            r#""/w/target/x/release/libquadftc.dll.a","/w/target/x/release/libquadftc.rlib"],"#,
            r#""executable":null,"fresh":true}"#,
            "\n",
            r#"{"reason":"compiler-artifact","target":{"kind":["bin"],"name":"fmuhost"},"#,
            r#""filenames":["/w/target/x/release/fmuhost.exe"],"executable":"/w/target/x/release/fmuhost.exe"}"#,
            "\n",
            r#"{"reason":"build-finished","success":true}"#,
        );
        let files = artifact_files(out);
        let names: Vec<_> = files.iter().map(|f| f.to_string_lossy().into_owned()).collect();
        assert_eq!(
            names,
            [
                "/w/target/x/release/quadftc.dll",
                "/w/target/x/release/libquadftc.dll.a",
                "/w/target/x/release/libquadftc.rlib",
                "/w/target/x/release/fmuhost.exe",
                "/w/target/x/release/fmuhost.exe"
            ]
        );
    }

    #[test]
    fn versions_sort_numerically() {
        assert!(version_key("llvm-14") > version_key("llvm-9"));
        assert!(version_key("14.0.10") > version_key("14.0.6"));
        assert_eq!(version_key("clang-15.0.7"), vec![15, 0, 7]);
    }
}
