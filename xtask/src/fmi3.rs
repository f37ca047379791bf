//! The FMI 3.0 FMUs: target/fmu/fmi3/<id>.fmu beside the FMI 2.0 ones, from the same stripped
//! binary (it exports both the fmi2* and the fmi3* functions) and the FMI 3.0 modelDescription.xml
//! the describe binary wrote into `<stage>/fmi3/<id>/`.

use std::fs;
use std::path::Path;

use crate::{add_file, add_gui_files, add_licenses, R};

/// The FMUs shipped with an FMI 3.0 interface too (the test model is only for the tests).
pub const FMI3_FMUS: &[&str] = &["quadftc", "quadplant", "fmi2testmodel"];

/// Writes `<out>/fmi3/<id>.fmu`: modelDescription.xml, documentation/index.html (and its
/// figure), the icon and terminalsAndIcons/terminalsAndIcons.xml, licenses/,
/// binaries/x86_64-linux/<id>.so and, when built, binaries/aarch64-linux/<id>.so and
/// binaries/x86_64-windows/<id>.dll (FMI 3.0 platform tuples, section 2.5.1.1): the stripped
/// libraries already zipped into the FMI 2.0 FMU, and the aarch64 one, which FMI 2.0 cannot name.
pub fn package(out: &Path, stage: &Path, id: &str, so: &Path, arm: Option<&Path>, dll: Option<&Path>) -> R {
    if !FMI3_FMUS.contains(&id) {
        return Ok(());
    }
    let dir = out.join("fmi3");
    fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let path = dir.join(format!("{id}.fmu"));
    let f = fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(f);
    let s = stage.join("fmi3").join(id);
    add_file(&mut zip, "modelDescription.xml", &s.join("modelDescription.xml"))?;
    add_file(&mut zip, "documentation/index.html", &s.join("documentation/index.html"))?;
    // FMI 3.0's icon is terminalsAndIcons/icon.png; model.png (FMI 2.0's place) for the tools
    // that look there only.
    add_gui_files(&mut zip, id, &["model.png", "terminalsAndIcons/icon.png"])?;
    let terminals = s.join("terminalsAndIcons/terminalsAndIcons.xml");
    if terminals.exists() {
        add_file(&mut zip, "terminalsAndIcons/terminalsAndIcons.xml", &terminals)?;
    }
    add_licenses(&mut zip, "licenses", stage)?;
    add_file(&mut zip, &format!("binaries/x86_64-linux/{id}.so"), so)?;
    if let Some(arm) = arm {
        add_file(&mut zip, &format!("binaries/aarch64-linux/{id}.so"), arm)?;
    }
    if let Some(dll) = dll {
        add_file(&mut zip, &format!("binaries/x86_64-windows/{id}.dll"), dll)?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    eprintln!("xtask: wrote {}", path.display());
    Ok(())
}
