//! The packaged FMUs carry their committed modelDescription.xml (the FMU crates' tests check
//! that it is what the code generates) with stripped binaries that export the fmi2 functions and
//! need nothing beyond the C runtime.

use std::io::Read;

mod common;

/// Libraries every Linux has: the C runtime, libm, libgcc_s, the loader (libpthread and libdl
/// on older glibc).
const ALLOWED: &[&str] =
    &["libc.so.6", "libm.so.6", "libgcc_s.so.1", "ld-linux-x86-64.so.2", "libpthread.so.0", "libdl.so.2", "librt.so.1"];

#[test]
fn packaged_binaries_need_only_the_c_runtime() {
    quad_testkit::needs_fmus!();
    for id in ["quadftc", "quadplant"] {
        let fmu = common::fmu_dir().join(format!("{id}.fmu"));
        let file = std::fs::File::open(&fmu).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
        let mut zip = zip::ZipArchive::new(file).unwrap();
        let names: Vec<String> = zip.file_names().map(String::from).collect();
        for required in ["modelDescription.xml", "documentation/index.html", &format!("binaries/linux64/{id}.so")] {
            assert!(names.iter().any(|n| n == required), "{id}.fmu lacks {required}: {names:?}");
        }
        let mut so = Vec::new();
        zip.by_name(&format!("binaries/linux64/{id}.so")).unwrap().read_to_end(&mut so).unwrap();
        let elf = goblin::elf::Elf::parse(&so).unwrap();
        for lib in &elf.libraries {
            assert!(ALLOWED.contains(lib), "{id}.so needs {lib}");
        }
        let exported: Vec<&str> = elf
            .dynsyms
            .iter()
            .filter(|s| s.st_value != 0 && s.is_function())
            .filter_map(|s| elf.dynstrtab.get_at(s.st_name))
            .filter(|n| n.starts_with("fmi2"))
            .collect();
        // The plant adds the ten Model Exchange functions.
        let expected = if id == "quadplant" { 44 } else { 34 };
        assert_eq!(exported.len(), expected, "{id}.so exports {exported:?}");
        let mut md = String::new();
        zip.by_name("modelDescription.xml").unwrap().read_to_string(&mut md).unwrap();
        let committed = common::root().join("fmu").join(id).join("modelDescription.xml");
        let committed = std::fs::read_to_string(committed).unwrap();
        assert_eq!(md, committed, "{id}.fmu carries a modelDescription.xml other than the committed one");
        let symtab = elf.syms.iter().count();
        assert!(
            symtab == 0 && elf.section_headers.iter().all(|h| elf.shdr_strtab.get_at(h.sh_name) != Some(".debug_info")),
            "{id}.so is shipped stripped ({symtab} static symbols)"
        );
    }
}
