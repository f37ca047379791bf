//! quadsim: the native co-simulation driver.
//!
//!     quadsim [--catalog DIR] [--fmu-dir D] [--out D] [--step H] [--set side.name=v] [--list] [experiment ..]
//!         runs catalogue experiments (default: those tagged "demo"; names match as prefixes),
//!         writes <out>/<name>.csv and prints the results table
//!     quadsim batch [--catalog DIR] [--fmu-dir D] [--trace-dir D] [cases.jsonl | -]
//!         catalogue entries as JSON lines in, result rows as JSON lines out (stdout)
//!     quadsim ssp [--catalog DIR] [--fmu-dir D] <stage-dir> <OspSystemStructure.xml>
//!         writes the SSP system (SystemStructure.ssd, resources/*.ssv) and the OSP configuration
//!     quadsim entries [--catalog DIR]
//!         the catalogue's experiments as written, one JSON line each
//!     quadsim schedule [--catalog DIR] [--inputs] [NAME .. | -]
//!         each experiment's concrete schedule, one JSON line each (Spec::schedule): the
//!         parameters of both FMUs, the faults, step, stop, metric windows and bounds; with
//!         --inputs every communication point and the scripted inputs at each. No NAME: every
//!         catalogue entry; "-": catalogue entries as JSON lines on stdin
//!     quadsim metrics [--catalog DIR] TRACE.csv [NAME | -]
//!         the metrics of a trajectory (a CSV as quadsim or the fmpy harness writes it) and the
//!         bounds it violates, as JSON: {"metrics": .., "violations": [..]}; the experiment is
//!         the catalogue's NAME or one JSON entry on stdin
//!     quadsim metrics --columns
//!         the outputs the metrics read, as a JSON list (a run may record only these)

use std::io::{BufRead, Write};
use std::path::PathBuf;

use quadsim::catalog::{Catalog, Entry, Param, Spec};
use quadsim::metrics::{violations, Metrics, COLUMNS};

struct Common {
    catalog: Option<PathBuf>,
    fmu_dir: PathBuf,
    rest: Vec<String>,
}

impl Common {
    fn catalog(&self) -> Catalog {
        let r = match &self.catalog {
            Some(d) => Catalog::load(d),
            None if PathBuf::from("experiments/catalog.toml").exists() => Catalog::load("experiments".as_ref()),
            None => Ok(Catalog::builtin().clone()),
        };
        r.unwrap_or_else(|e| die(&format!("the catalogue: {e}")))
    }
}

/// Writes a line to stdout. A reader that has gone away (`quadsim --list | head`) ends the
/// program quietly, as Unix tools do, where println! would panic.
fn say(line: impl std::fmt::Display) {
    writeln!(std::io::stdout().lock(), "{line}").unwrap_or_else(|e| stdout_failed(e));
}

fn stdout_failed(e: std::io::Error) -> ! {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    die(&format!("stdout: {e}"))
}

fn die(msg: &str) -> ! {
    eprintln!("quadsim: {msg}");
    std::process::exit(2)
}

/// Pulls --catalog and --fmu-dir out of the arguments.
fn common(args: Vec<String>) -> Common {
    let mut c = Common { catalog: None, fmu_dir: "target/fmu".into(), rest: vec![] };
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--catalog" => c.catalog = Some(it.next().unwrap_or_else(|| die("--catalog DIR")).into()),
            "--fmu-dir" => c.fmu_dir = it.next().unwrap_or_else(|| die("--fmu-dir DIR")).into(),
            _ => c.rest.push(a),
        }
    }
    c
}

fn fmt(x: Option<f64>, scale: f64, unit: &str) -> String {
    x.map_or("-".into(), |v| format!("{:.1} {unit}", v * scale))
}

/// --set ctrl.NAME=VALUE | plant.NAME=VALUE (Real; i:VALUE Integer; b:VALUE Boolean)
fn set(spec: &mut Spec, a: &str) {
    let (lhs, rhs) = a.split_once('=').unwrap_or_else(|| die("--set side.name=value"));
    let (side, name) = lhs.split_once('.').unwrap_or_else(|| die("--set side.name=value"));
    let v = if let Some(i) = rhs.strip_prefix("i:") {
        Param::Int(i.parse().unwrap_or_else(|_| die("--set: an integer")))
    } else if let Some(b) = rhs.strip_prefix("b:") {
        Param::Bool(b == "1" || b == "true")
    } else {
        Param::Real(rhs.parse().unwrap_or_else(|_| die("--set: a number")))
    };
    let m = if side == "plant" { &mut spec.plant } else { &mut spec.ctrl };
    m.insert(name.to_string(), v);
}

fn table_row(s: &Spec, m: &Metrics) -> String {
    let outcome =
        if m.outcome == "landed" { format!("landed at {:.2} m/s", m.impact_speed) } else { m.outcome.clone() };
    format!(
        "| {} | {} | {} | {} | {:.1} mm | {} | {:.1} mm | {:.2} rad/s | {} |",
        s.name,
        if m.detected_rotor > 0 { format!("rotor {}", m.detected_rotor) } else { "-".into() },
        fmt(m.detection_time, 1e3, "ms"),
        fmt(m.switch_time, 1e3, "ms"),
        m.max_alt_drop * 1e3,
        fmt(m.recovery_time, 1.0, "s"),
        m.horiz_rms_after_fault * 1e3,
        m.final_yaw_rate,
        outcome
    )
}

fn experiments(c: Common) {
    let cat = c.catalog();
    let mut out = PathBuf::from("target/demo");
    let (mut step, mut names, mut sets) = (None, vec![], vec![]);
    let mut it = c.rest.into_iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = it.next().unwrap_or_else(|| die("--out DIR")).into(),
            "--step" => step = Some(it.next().and_then(|h| h.parse::<f64>().ok()).unwrap_or_else(|| die("--step H"))),
            "--set" => sets.push(it.next().unwrap_or_else(|| die("--set side.name=value"))),
            "--list" => {
                for e in &cat.entries {
                    say(format_args!("{}\t{}\t{}", e.name, e.tags.join(","), e.description));
                }
                return;
            }
            _ => names.push(a),
        }
    }
    let specs = cat.specs().unwrap_or_else(|e| die(&e));
    let chosen: Vec<Spec> = if names.is_empty() {
        specs.into_iter().filter(|s| s.has_tag("demo")).collect()
    } else {
        specs.into_iter().filter(|s| names.iter().any(|n| s.name.starts_with(n.as_str()))).collect()
    };
    if chosen.is_empty() {
        die(&format!("no experiment matches {names:?}; --list shows them"));
    }
    std::fs::create_dir_all(&out).unwrap_or_else(|e| die(&format!("{}: {e}", out.display())));
    say("| experiment | detected | detection | switch | alt. drop | recovery (5 cm) | horiz. RMS after fault | \
        final yaw rate | outcome |");
    say("|---|---|---|---|---|---|---|---|---|");
    let mut failed = false;
    for (i, mut s) in chosen.into_iter().enumerate() {
        if let Some(h) = step {
            s.step = h;
        }
        for a in &sets {
            set(&mut s, a);
        }
        eprint!("[{}] {} ...", i + 1, s.name);
        let t0 = std::time::Instant::now();
        match s.run(&c.fmu_dir) {
            Ok(tr) => {
                tr.write_csv(&out.join(format!("{}.csv", s.name))).unwrap_or_else(|e| die(&format!("CSV: {e}")));
                let m = Metrics::of_spec(&s, &tr);
                eprintln!(" {:.1} s", t0.elapsed().as_secs_f64());
                say(table_row(&s, &m));
            }
            Err(err) => {
                failed = true;
                eprintln!(" failed: {err}");
            }
        }
    }
    if failed {
        std::process::exit(1);
    }
}

fn batch(c: Common) {
    let cat = c.catalog();
    let mut opts = quadsim::batch::Options::default();
    let mut input = None;
    let mut it = c.rest.into_iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--trace-dir" => {
                let d = PathBuf::from(it.next().unwrap_or_else(|| die("--trace-dir DIR")));
                std::fs::create_dir_all(&d).unwrap_or_else(|e| die(&format!("{}: {e}", d.display())));
                opts.trace_dir = Some(d);
            }
            _ => input = Some(a),
        }
    }
    let reader: Box<dyn BufRead> = match input.as_deref() {
        None | Some("-") => Box::new(std::io::stdin().lock()),
        Some(p) => {
            Box::new(std::io::BufReader::new(std::fs::File::open(p).unwrap_or_else(|e| die(&format!("{p}: {e}")))))
        }
    };
    let stdout = std::io::stdout().lock();
    match quadsim::batch::run(&cat, &c.fmu_dir, reader, stdout, &opts) {
        Ok((n, failed)) => eprintln!("quadsim batch: {n} runs, {failed} failed"),
        Err(e) => die(&e),
    }
}

fn ssp(c: Common) {
    let cat = c.catalog();
    let [dir, osp] = c.rest.as_slice() else {
        die("usage: quadsim ssp [--fmu-dir D] <stage-dir> <OspSystemStructure.xml>")
    };
    quadsim::ssp::write(&cat, &c.fmu_dir, dir.as_ref(), osp.as_ref()).unwrap_or_else(|e| die(&e));
}

/// The specs the arguments name: catalogue names, "-" (JSON entries on stdin), or every entry.
fn named_specs(cat: &Catalog, names: &[String]) -> Vec<Spec> {
    let r = if names.is_empty() {
        cat.specs()
    } else if names == ["-"] {
        std::io::stdin()
            .lock()
            .lines()
            .map(|l| l.map_err(|e| format!("stdin: {e}")))
            .filter(|l| l.as_ref().map_or(true, |l| !l.trim().is_empty()))
            .map(|l| {
                let e: Entry = serde_json::from_str(&l?).map_err(|e| format!("not a catalogue entry: {e}"))?;
                cat.resolve(&e)
            })
            .collect()
    } else {
        names.iter().map(|n| cat.spec(n)).collect()
    };
    r.unwrap_or_else(|e| die(&e))
}

fn entries(c: Common) {
    for e in &c.catalog().entries {
        say(serde_json::to_string(e).unwrap_or_else(|e| die(&e.to_string())));
    }
}

fn schedule(c: Common) {
    let cat = c.catalog();
    let inputs = c.rest.iter().any(|a| a == "--inputs");
    let names: Vec<String> = c.rest.iter().filter(|a| *a != "--inputs").cloned().collect();
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    for s in named_specs(&cat, &names) {
        let j = s.schedule(inputs).unwrap_or_else(|e| die(&e));
        writeln!(out, "{j}").unwrap_or_else(|e| stdout_failed(e));
    }
    out.flush().unwrap_or_else(|e| stdout_failed(e));
}

fn metrics(c: Common) {
    if c.rest == ["--columns"] {
        say(serde_json::json!(COLUMNS));
        return;
    }
    let cat = c.catalog();
    let (trace, names) = match c.rest.split_first() {
        Some((t, rest)) if rest.len() <= 1 => (t, if rest.is_empty() { vec!["-".into()] } else { rest.to_vec() }),
        _ => die("usage: quadsim metrics [--catalog DIR] TRACE.csv [NAME | -]"),
    };
    let [spec] = named_specs(&cat, &names).try_into().unwrap_or_else(|_| die("metrics: one experiment"));
    let tr = quadsim::Trace::read_csv(trace.as_ref()).unwrap_or_else(|e| die(&e));
    let missing: Vec<&str> = COLUMNS.iter().copied().filter(|n| !tr.names.iter().any(|m| m == n)).collect();
    if !missing.is_empty() {
        die(&format!("{trace}: the metrics need the columns {missing:?}"));
    }
    let m = Metrics::of_spec(&spec, &tr);
    say(serde_json::json!({ "metrics": m.to_json(), "violations": violations(&spec, &m) }));
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("batch") => batch(common(args.split_off(1))),
        Some("ssp") => ssp(common(args.split_off(1))),
        Some("entries") => entries(common(args.split_off(1))),
        Some("schedule") => schedule(common(args.split_off(1))),
        Some("metrics") => metrics(common(args.split_off(1))),
        _ => experiments(common(args)),
    }
}
