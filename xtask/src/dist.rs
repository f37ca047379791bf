//! `cargo xtask dist [--platform ..]`: the release bundle target/dist/quadftc-<version>.zip, made
//! from what `cargo xtask fmu` packages (the same arguments are passed on to it): the FMI 2.0 and
//! 3.0 FMUs, the SSP and OSP system files, the licences, a README for the bundle and the SHA-256
//! checksums of every file (SHA256SUMS, in the format `sha256sum -c` reads), beside the zip its
//! own checksum (quadftc-<version>.zip.sha256). Deterministic: the entries are in a fixed order
//! with a fixed time stamp, so the same FMUs give the same bundle.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use crate::{root, LICENSES, R};

/// The workspace's version (the FMUs' `version` attribute is the same).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// (path in the bundle, path under target/fmu): what the bundle ships.
pub const FILES: [(&str, &str); 6] = [
    ("fmi2/quadftc.fmu", "quadftc.fmu"),
    ("fmi2/quadplant.fmu", "quadplant.fmu"),
    ("fmi3/quadftc.fmu", "fmi3/quadftc.fmu"),
    ("fmi3/quadplant.fmu", "fmi3/quadplant.fmu"),
    ("ssp/quad_system.ssp", "quad_system.ssp"),
    ("osp/OspSystemStructure.xml", "OspSystemStructure.xml"),
];

/// The bundle's README.txt.
pub fn readme() -> String {
    format!(
        "quadftc {VERSION}: a fault-tolerant quadcopter controller and its plant as FMUs\n\
         \n\
         fmi2/quadftc.fmu, fmi2/quadplant.fmu    FMI 2.0 Co-Simulation (binaries linux64, win64)\n\
         fmi3/quadftc.fmu, fmi3/quadplant.fmu    FMI 3.0 Co-Simulation (x86_64-linux, aarch64-linux,\n\
         \x20                                       x86_64-windows), with terminals and icons\n\
         ssp/quad_system.ssp                     SSP 1.0: both FMUs connected, four parameter sets\n\
         osp/OspSystemStructure.xml              OSP libcosim: put it beside fmi2/*.fmu (it names\n\
         \x20                                       quadftc.fmu and quadplant.fmu in its folder)\n\
         LICENSE-MIT, LICENSE-APACHE             the licence: either, at your option\n\
         SHA256SUMS                              checksums: sha256sum -c SHA256SUMS\n\
         \n\
         Connect every plant output to the controller input of the same name and the controller's\n\
         F_cmd_1..4 back to the plant (FMI 3.0: the terminals measurements and commands), set the\n\
         controller's z_ref and the plant's z0, step 1 ms, and lose a rotor with the plant's input\n\
         loss_2 = 1 or its parameters fault_rotor and fault_time. Each FMU's documentation/index.html\n\
         lists every variable; the project's README has the rest.\n"
    )
}

/// The lowercase hex SHA-256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

fn read(path: &Path) -> R<Vec<u8>> {
    fs::read(path).map_err(|e| format!("{}: {e} (run `cargo xtask fmu` first)", path.display()))
}

/// The bundle's entries (name under quadftc-<version>/, bytes) from the FMUs in `fmu_dir`,
/// SHA256SUMS last.
pub fn entries(fmu_dir: &Path) -> R<Vec<(String, Vec<u8>)>> {
    let mut out = vec![];
    for (name, src) in FILES {
        out.push((name.to_string(), read(&fmu_dir.join(src))?));
    }
    for name in LICENSES {
        out.push((name.to_string(), read(&root().join(name))?));
    }
    out.push(("README.txt".to_string(), readme().into_bytes()));
    let sums: String = out.iter().map(|(name, data)| format!("{}  {name}\n", sha256_hex(data))).collect();
    out.push(("SHA256SUMS".to_string(), sums.into_bytes()));
    Ok(out)
}

/// Writes `<out>/quadftc-<version>.zip` (every entry under quadftc-<version>/) and its
/// `.sha256`; returns the zip's path.
pub fn write_bundle(fmu_dir: &Path, out: &Path) -> R<PathBuf> {
    fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let top = format!("quadftc-{VERSION}");
    let path = out.join(format!("{top}.zip"));
    let f = fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(f);
    // The FMUs are zips already: stored, not compressed again; a fixed time for the same bytes.
    let opts =
        zip::write::SimpleFileOptions::default().last_modified_time(zip::DateTime::default()).unix_permissions(0o644);
    for (name, data) in entries(fmu_dir)? {
        let method = if name.ends_with(".fmu") || name.ends_with(".ssp") {
            zip::CompressionMethod::Stored
        } else {
            zip::CompressionMethod::Deflated
        };
        zip.start_file(format!("{top}/{name}"), opts.compression_method(method)).map_err(|e| e.to_string())?;
        zip.write_all(&data).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    let sum = format!("{}  {top}.zip\n", sha256_hex(&read(&path)?));
    let sum_path = out.join(format!("{top}.zip.sha256"));
    fs::write(&sum_path, sum).map_err(|e| format!("{}: {e}", sum_path.display()))?;
    eprintln!("xtask: wrote {} and {}", path.display(), sum_path.display());
    Ok(path)
}

/// `cargo xtask dist [args of fmu]`: the FMUs, then the bundle.
pub fn dist(args: &[String]) -> R {
    crate::fmu(args)?;
    write_bundle(&root().join("target/fmu"), &root().join("target/dist")).map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;

    /// A bundle of stand-in FMUs: every file under quadftc-<version>/, the FMUs stored byte for
    /// byte, SHA256SUMS naming every other entry with its checksum, and the zip's own checksum.
    #[test]
    fn the_bundle_holds_every_file_with_its_checksum() {
        let tmp = std::env::temp_dir().join(format!("xtask-dist-{}", std::process::id()));
        let fmus = tmp.join("fmu");
        fs::create_dir_all(fmus.join("fmi3")).unwrap();
        for (_, src) in FILES {
            fs::write(fmus.join(src), format!("stand-in {src}")).unwrap();
        }
        let path = write_bundle(&fmus, &tmp.join("dist")).unwrap();
        let mut zip = zip::ZipArchive::new(fs::File::open(&path).unwrap()).unwrap();
        let top = format!("quadftc-{VERSION}/");
        let mut names = vec![];
        let mut files = std::collections::BTreeMap::new();
        for i in 0..zip.len() {
            let mut e = zip.by_index(i).unwrap();
            let mut data = vec![];
            e.read_to_end(&mut data).unwrap();
            let name = e.name().strip_prefix(&top).expect("under the top folder").to_string();
            names.push(name.clone());
            files.insert(name, data);
        }
        let mut want: Vec<String> = FILES.iter().map(|(n, _)| n.to_string()).collect();
        want.extend(LICENSES.iter().map(|n| n.to_string()));
        want.extend(["README.txt".to_string(), "SHA256SUMS".to_string()]);
        assert_eq!(names, want);
        assert_eq!(files["fmi3/quadplant.fmu"], b"stand-in fmi3/quadplant.fmu");
        let sums = String::from_utf8(files["SHA256SUMS"].clone()).unwrap();
        assert_eq!(sums.lines().count(), want.len() - 1);
        for line in sums.lines() {
            let (sum, name) = line.split_once("  ").unwrap();
            assert_eq!(sum, sha256_hex(&files[name]), "{name}");
        }
        assert!(String::from_utf8(files["README.txt"].clone()).unwrap().contains(VERSION));
        let own = fs::read_to_string(path.with_extension("zip.sha256")).unwrap();
        assert_eq!(own, format!("{}  quadftc-{VERSION}.zip\n", sha256_hex(&fs::read(&path).unwrap())));
        // The same inputs give the same bytes.
        let first = fs::read(&path).unwrap();
        write_bundle(&fmus, &tmp.join("dist")).unwrap();
        assert_eq!(fs::read(&path).unwrap(), first);
        let _ = fs::remove_dir_all(&tmp);
    }

    #[test]
    fn sha256_of_a_known_text() {
        assert_eq!(sha256_hex(b"abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    }
}
