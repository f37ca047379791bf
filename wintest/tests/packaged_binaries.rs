//! The binaries as `cargo xtask fmu` packages them: each FMU carries binaries/linux64 and (unless
//! packaged with `--platform linux64`, when the win64 test is skipped) binaries/win64; the DLL is a 64-bit PE exporting the 34 fmi2 functions (the plant 44, with Model Exchange) and importing only DLLs
//! that every Windows 10 has; both are stripped (the debug information stays under target/).

use std::io::Read;

/// System DLLs: Rust's std and the mingw C runtime import from these (userenv for the home
/// directory, ws2_32 for std::net, both linked by std whether used or not). bcryptprimitives.dll
/// (ProcessPrng) is why Windows 10 or later is needed.
const WINDOWS_DLLS: &[&str] = &[
    "kernel32.dll",
    "msvcrt.dll",
    "ntdll.dll",
    "userenv.dll",
    "ws2_32.dll",
    "bcryptprimitives.dll",
    "api-ms-win-core-synch-l1-2-0.dll",
];

/// The FMU's Linux library and, with `win64`, its DLL. Exactly one library per platform packaged:
/// in particular no test fixture (the wine ProcessPrng stand-in) or import library.
fn fmu_files(id: &str, win64: bool) -> (Vec<u8>, Option<Vec<u8>>) {
    let fmu = quad_testkit::fmu_dir().join(format!("{id}.fmu"));
    let file =
        std::fs::File::open(&fmu).unwrap_or_else(|e| panic!("{}: {e} (run `cargo xtask fmu` first)", fmu.display()));
    let mut zip = zip::ZipArchive::new(file).unwrap();
    let mut bins: Vec<&str> = zip.file_names().filter(|n| n.starts_with("binaries/")).collect();
    bins.sort();
    let (so, dll) = (format!("binaries/linux64/{id}.so"), format!("binaries/win64/{id}.dll"));
    let want = if win64 { vec![so.clone(), dll.clone()] } else { vec![so.clone()] };
    // Without win64 the DLL may be there or not (`cargo xtask fmu --platform linux64` leaves none).
    bins.retain(|b| win64 || *b != dll);
    assert_eq!(bins, want, "{id}.fmu");
    let mut read = |name: String| {
        let mut buf = Vec::new();
        zip.by_name(&name)
            .unwrap_or_else(|e| panic!("{id}.fmu: {name}: {e} (cargo xtask fmu without --platform linux64)"))
            .read_to_end(&mut buf)
            .unwrap();
        buf
    };
    (read(so), win64.then(|| read(dll)))
}

#[test]
fn win64_dlls_export_fmi2_and_import_only_system_dlls() {
    quad_testkit::needs_win64_fmus!();
    for id in ["quadftc", "quadplant", "fmi2testmodel"] {
        let dll = fmu_files(id, true).1.unwrap();
        let pe = goblin::pe::PE::parse(&dll).unwrap();
        assert!(pe.is_64 && pe.is_lib, "{id}.dll: is_64 {} is_lib {}", pe.is_64, pe.is_lib);
        let mut fmi2: Vec<&str> = pe.exports.iter().filter_map(|e| e.name).filter(|n| n.starts_with("fmi2")).collect();
        fmi2.sort();
        fmi2.dedup();
        // the 34 of Co-Simulation and the common functions; the plant also the 10 of Model Exchange
        let want = if id == "quadplant" { 44 } else { 34 };
        assert_eq!(fmi2.len(), want, "{id}.dll exports {fmi2:?}");
        for f in ["fmi2Instantiate", "fmi2DoStep", "fmi2GetReal", "fmi2SerializeFMUstate", "fmi2FreeInstance"] {
            assert!(fmi2.contains(&f), "{id}.dll lacks {f}");
        }
        for lib in &pe.libraries {
            assert!(WINDOWS_DLLS.contains(&lib.to_ascii_lowercase().as_str()), "{id}.dll imports {lib}");
        }
        assert!(pe.libraries.iter().any(|l| l.eq_ignore_ascii_case("kernel32.dll")), "{:?}", pe.libraries);
        // Stripped: no COFF symbol table, no DWARF sections.
        assert_eq!(pe.header.coff_header.number_of_symbol_table, 0, "{id}.dll has a symbol table");
        let names: Vec<String> =
            pe.sections.iter().map(|s| String::from_utf8_lossy(&s.name).trim_end_matches('\0').to_string()).collect();
        assert!(!names.iter().any(|n| n.starts_with(".debug") || n.starts_with('/')), "{id}.dll sections {names:?}");
        assert!(dll.len() < 4 << 20, "{id}.dll is {} bytes", dll.len());
    }
}

#[test]
fn linux64_libraries_are_stripped() {
    quad_testkit::needs_fmus!();
    for id in ["quadftc", "quadplant", "fmi2testmodel"] {
        let (so, _) = fmu_files(id, false);
        let elf = goblin::elf::Elf::parse(&so).unwrap();
        let names: Vec<&str> = elf.section_headers.iter().filter_map(|s| elf.shdr_strtab.get_at(s.sh_name)).collect();
        assert!(!names.iter().any(|n| n.starts_with(".debug") || *n == ".symtab"), "{id}.so sections {names:?}");
        // The exported functions live in the dynamic symbol table, which strip keeps.
        let exported = elf.dynsyms.iter().filter(|s| s.st_value != 0 && s.is_function()).count();
        assert!(exported >= 34, "{id}.so exports {exported} functions");
    }
}
