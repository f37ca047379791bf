//! Writes this FMU's modelDescription.xml and documentation/index.html into `<stage-dir>/quadplant/`
//! (`cargo xtask fmu` zips them with the binaries), and the FMI 3.0 pair into
//! `<stage-dir>/fmi3/quadplant/`.
fn main() -> std::io::Result<()> {
    let dir = std::env::args().nth(1).expect("usage: quadplant-describe <stage-dir>");
    fmi2_cs::xml::write_stage::<quadplant::Plant>(dir.as_ref(), quadplant::DOC_HTML)?;
    fmi3_cs::xml::write_stage::<quadplant::Plant>(dir.as_ref(), quadplant::DOC_HTML)
}
