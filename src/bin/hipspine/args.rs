//! A small, strict command-line parser: `--flag value`, `--flag=value` and boolean `--switch`.
//! Every error names the argument, the accepted range and the value given.

use std::collections::BTreeMap;

pub struct Args {
    values: BTreeMap<String, String>,
    switches: Vec<String>,
    used: std::cell::RefCell<Vec<String>>,
}

impl Args {
    /// `switch_names` are the flags that take no value (e.g. `json`, `csv`, `urdf`).
    pub fn parse(raw: &[String], switch_names: &[&str]) -> Result<Args, String> {
        let mut values = BTreeMap::new();
        let mut switches = Vec::new();
        let mut i = 0;
        while i < raw.len() {
            let a = &raw[i];
            let Some(name) = a.strip_prefix("--") else {
                return Err(format!("unexpected argument `{a}` (options start with --)"));
            };
            if let Some((k, v)) = name.split_once('=') {
                values.insert(k.to_string(), v.to_string());
            } else if switch_names.contains(&name) {
                switches.push(name.to_string());
            } else {
                let Some(v) = raw.get(i + 1) else {
                    return Err(format!("`--{name}` needs a value"));
                };
                values.insert(name.to_string(), v.clone());
                i += 1;
            }
            i += 1;
        }
        Ok(Args { values, switches, used: Default::default() })
    }

    pub fn flag(&self, name: &str) -> bool {
        self.used.borrow_mut().push(name.to_string());
        self.switches.iter().any(|s| s == name)
    }

    pub fn string(&self, name: &str) -> Option<String> {
        self.used.borrow_mut().push(name.to_string());
        self.values.get(name).cloned()
    }

    /// A number in `[lo, hi]`, or `default` when absent.
    pub fn number(&self, name: &str, default: f64, lo: f64, hi: f64, unit: &str) -> Result<f64, String> {
        match self.string(name) {
            None => Ok(default),
            Some(s) => parse_number(name, &s, lo, hi, unit),
        }
    }

    /// An integer in `[lo, hi]`, or `default` when absent.
    pub fn integer(&self, name: &str, default: usize, lo: usize, hi: usize) -> Result<usize, String> {
        match self.string(name) {
            None => Ok(default),
            Some(s) => match s.trim().parse::<usize>() {
                Ok(v) if v >= lo && v <= hi => Ok(v),
                _ => Err(format!("`--{name}` must be an integer between {lo} and {hi}, got `{s}`")),
            },
        }
    }

    /// Fails on any option that the command did not read (a typo must not pass silently).
    pub fn finish(&self) -> Result<(), String> {
        let used = self.used.borrow();
        for k in self.values.keys().chain(self.switches.iter()) {
            if !used.contains(k) {
                return Err(format!("unknown option `--{k}` for this command (see `hipspine --help`)"));
            }
        }
        Ok(())
    }
}

pub fn parse_number(name: &str, s: &str, lo: f64, hi: f64, unit: &str) -> Result<f64, String> {
    let unit = match unit {
        "" => String::new(),
        "°" => unit.to_string(),
        _ => format!(" {unit}"),
    };
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= lo && v <= hi => Ok(v),
        Ok(_) => Err(format!("`--{name}` must be between {lo} and {hi}{unit}, got {s}")),
        Err(_) => Err(format!("`--{name}` must be a number between {lo} and {hi}{unit}, got `{s}`")),
    }
}
