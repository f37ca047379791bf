//! `cargo xtask results`: docs/results.md from the outputs the other tasks left under target/,
//! stamped with the date and the commit, each part with the command that made it. A part whose
//! output is missing is named with its command, never filled from an older file.

use std::fs;
use std::path::Path;
use std::process::Command;

use super::{root, R};

/// The campaign directories collected, in the order written: (directory under target/, title).
const CAMPAIGNS: &[(&str, &str)] = &[
    ("campaign", "Fault campaign"),
    ("campaign-vehicles", "Fault campaign over vehicle sizes"),
    ("healthy", "Healthy campaign (false alarms)"),
    ("campaign_wind", "Fault campaign at cruise in wind"),
    ("healthy_wind", "Healthy campaign at cruise in wind (false alarms)"),
];
/// Fault campaigns on further seeds: target/campaign-seed-<S> (`--out target/campaign-seed-<S>`),
/// in the order of their names.
const SEED_PREFIX: &str = "campaign-seed-";

pub fn results() -> R {
    let root = root();
    let target = root.join("target");
    let mut md = String::new();
    md.push_str("# Results\n\n");
    md.push_str(&format!(
        "Written by `cargo xtask results` on {} at commit {}{}.\n\
         Each part is the output of the command named with it, as found under target/; rerun the\n\
         commands, then `cargo xtask results`, to renew this file. What the numbers mean:\n\
         README.md (\"Results\") and docs/ftc_real_motors.md.\n",
        today()?,
        git(&["rev-parse", "HEAD"])?,
        if git(&["status", "--porcelain", "--untracked-files=no"])?.is_empty() {
            ""
        } else {
            " (with uncommitted changes)"
        }
    ));
    md.push_str(&part(
        "Demo experiments",
        "cargo xtask demo",
        read(&target.join("demo/summary.md")).map(|t| format!("{}\n\nFigures: target/demo/.\n", t.trim_end())),
    ));
    let mut seeds: Vec<String> = fs::read_dir(&target)
        .map(|r| {
            r.filter_map(|e| e.ok()?.file_name().into_string().ok()).filter(|n| n.starts_with(SEED_PREFIX)).collect()
        })
        .unwrap_or_default();
    seeds.sort();
    let titled = seeds.iter().map(|n| (n.as_str(), format!("Fault campaign, seed {}", &n[SEED_PREFIX.len()..])));
    let all: Vec<(&str, String)> = CAMPAIGNS.iter().map(|&(d, t)| (d, t.to_string())).chain(titled).collect();
    for (dir, title) in &all {
        let d = target.join(dir);
        let cmd = campaign_command(&d, dir);
        md.push_str(&part(title, &cmd, read(&d.join("summary.md"))));
        // The optimal-transition study of its lost runs, where one was made (studies/transition.py
        // writes flyable.md beside the campaign, its command first).
        if let Some(f) = read(&d.join("flyable.md")) {
            md.push_str(&format!("\n### What can be flown\n\n{}\n", f.trim_end()));
        }
    }
    md.push_str(&part("Benchmarks", "cargo xtask bench", bench_table(&root)?));
    let out = root.join("docs/results.md");
    fs::write(&out, md).map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    eprintln!("xtask: wrote {}", out.display());
    Ok(())
}

fn part(title: &str, cmd: &str, body: Option<String>) -> String {
    match body {
        Some(b) => format!("\n## {title}\n\n`{cmd}`\n\n{}\n", b.trim_end()),
        None => format!("\n## {title}\n\nNot run at this commit: `{cmd}`.\n"),
    }
}

fn read(p: &Path) -> Option<String> {
    fs::read_to_string(p).ok().filter(|t| !t.trim().is_empty())
}

/// The command that made a campaign directory, from the settings it recorded (campaign.json).
fn campaign_command(dir: &Path, name: &str) -> String {
    let meta = read(&dir.join("campaign.json")).unwrap_or_default();
    let runs = json_number(&meta, "runs").unwrap_or_else(|| "N".into());
    let seed = json_number(&meta, "seed").unwrap_or_else(|| "S".into());
    let wind = meta.contains("\"kind\": \"wind\"") || meta.contains("\"kind\": \"healthy_wind\"");
    let healthy = meta.contains("\"kind\": \"healthy") || (meta.is_empty() && name.starts_with("healthy"));
    let flags = format!("{}{}", if healthy { " --healthy" } else { "" }, if wind { " --wind" } else { "" });
    let mut cmd = format!("cargo xtask campaign{flags} --runs {runs} --seed {seed}");
    if meta.contains("\"raw_steps\": false") {
        cmd.push_str(" --raw-steps no");
    }
    if let Some(v) = json_list(&meta, "vehicle_mass") {
        cmd.push_str(&format!(" --vehicle-mass {}", v.join(" ")));
    }
    let default_out = format!("{}{}", if healthy { "healthy" } else { "campaign" }, if wind { "_wind" } else { "" });
    if name != default_out {
        cmd.push_str(&format!(" --out target/{name}"));
    }
    cmd
}

/// The number after `"key":` in a flat JSON object (campaign.json is written by
/// quadftc_sim.campaign with json.dumps; xtask has no JSON parser and needs none for this).
fn json_number(json: &str, key: &str) -> Option<String> {
    let rest = json_value(json, key)?;
    let n: String = rest.chars().take_while(|c| c.is_ascii_digit() || "+-.eE".contains(*c)).collect();
    (!n.is_empty()).then_some(n)
}

fn json_list(json: &str, key: &str) -> Option<Vec<String>> {
    let rest = json_value(json, key)?.strip_prefix('[')?;
    let inner = &rest[..rest.find(']')?];
    Some(inner.split(',').map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect())
}

fn json_value<'a>(json: &'a str, key: &str) -> Option<&'a str> {
    let at = json.find(&format!("\"{key}\""))? + key.len() + 2;
    Some(json[at..].trim_start().strip_prefix(':')?.trim_start())
}

/// benchmarks/table.py over target/criterion, if `cargo xtask bench` left estimates there.
fn bench_table(root: &Path) -> R<Option<String>> {
    if !root.join("target/criterion").is_dir() {
        return Ok(None);
    }
    let out = Command::new("python3")
        .current_dir(root)
        .args(["benchmarks/table.py", "target/criterion"])
        .output()
        .map_err(|e| format!("cannot run benchmarks/table.py: {e}"))?;
    if !out.status.success() {
        return Err(format!("benchmarks/table.py failed: {}", String::from_utf8_lossy(&out.stderr)));
    }
    let table = String::from_utf8_lossy(&out.stdout).to_string();
    Ok(table.contains("| benchmark |").then_some(table))
}

fn git(args: &[&str]) -> R<String> {
    let out =
        Command::new("git").current_dir(root()).args(args).output().map_err(|e| format!("cannot run git: {e}"))?;
    if !out.status.success() {
        return Err(format!("git {} failed: {}", args.join(" "), String::from_utf8_lossy(&out.stderr)));
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn today() -> R<String> {
    let out = Command::new("date").args(["-u", "+%Y-%m-%d"]).output().map_err(|e| format!("cannot run date: {e}"))?;
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_campaign_command_is_rebuilt_from_its_recorded_settings() {
        let dir = std::env::temp_dir().join(format!("xtask-results-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        fs::write(
            dir.join("campaign.json"),
            r#"{"runs": 10000, "seed": 1, "window": [10.0, 20.0], "vehicle_mass": [0.25, 4]}"#,
        )
        .unwrap();
        assert_eq!(
            campaign_command(&dir, "campaign-vehicles"),
            "cargo xtask campaign --runs 10000 --seed 1 --vehicle-mass 0.25 4 --out target/campaign-vehicles"
        );
        fs::write(dir.join("campaign.json"), r#"{"runs": 1000, "seed": 3, "build": "x"}"#).unwrap();
        assert_eq!(campaign_command(&dir, "campaign"), "cargo xtask campaign --runs 1000 --seed 3");
        fs::write(dir.join("campaign.json"), r#"{"runs": 500, "seed": 707, "kind": "healthy_wind"}"#).unwrap();
        assert_eq!(
            campaign_command(&dir, "healthy_wind"),
            "cargo xtask campaign --healthy --wind --runs 500 --seed 707"
        );
        fs::write(dir.join("campaign.json"), r#"{"runs": 1000, "seed": 606, "kind": "wind"}"#).unwrap();
        assert_eq!(campaign_command(&dir, "campaign_wind"), "cargo xtask campaign --wind --runs 1000 --seed 606");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_part_names_its_command() {
        assert_eq!(
            part("Benchmarks", "cargo xtask bench", None),
            "\n## Benchmarks\n\nNot run at this commit: `cargo xtask bench`.\n"
        );
        assert!(part("Demo", "cargo xtask demo", Some("| a |\n".into())).contains("`cargo xtask demo`\n\n| a |"));
    }
}
