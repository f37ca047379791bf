//! Writes this FMU's modelDescription.xml and documentation/index.html into `<stage-dir>/quadftc/`
//! (`cargo xtask fmu` zips them with the binaries), and the FMI 3.0 pair into
//! `<stage-dir>/fmi3/quadftc/`.
fn main() -> std::io::Result<()> {
    let dir = std::env::args().nth(1).expect("usage: quadftc-describe <stage-dir>");
    fmi2_cs::xml::write_stage::<quadftc::QuadFtc>(dir.as_ref(), quadftc::DOC_HTML)?;
    fmi3_cs::xml::write_stage::<quadftc::QuadFtc>(dir.as_ref(), quadftc::DOC_HTML)
}
