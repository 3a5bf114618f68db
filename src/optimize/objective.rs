//! What is optimised (`--objective`), read from the run's report: report.json
//! for the simulation, the `vermis theory --json` report for the theory.
//! Named objectives concern the first worm; any other number is reachable by
//! its report.json path, e.g. `worms[1].sim.max_backslip`.

use serde_json::Value;

use super::evaluate::Model;

/// An objective, maximised unless `--minimize`.
#[derive(Clone, Debug, PartialEq)]
pub enum Objective {
    /// Mean speed of the worm's centre of mass.
    Speed,
    /// Distance per actuator work: ⟨v⟩/⟨P_a⟩, the inverse of the cost of
    /// transport (spec 01 §3.4); simulation only, the theory alone has no
    /// power balance.
    Efficiency,
    /// Centre-of-mass displacement over the run (simulation only: the
    /// theory report gives the mean speed over whole periods).
    Distance,
    /// −⟨P_a⟩: less actuator power is better.
    Power,
    /// Any numeric field of the report, by path.
    Path(String),
}

impl Objective {
    /// `speed`, `efficiency`, `distance`, `power` or a report.json path.
    pub fn parse(s: &str) -> Result<Self, String> {
        Ok(match s.trim() {
            "" => {
                return Err(
                    "--objective: give speed, efficiency, distance, power or a report.json path"
                        .into(),
                );
            }
            "speed" => Self::Speed,
            "efficiency" => Self::Efficiency,
            "distance" => Self::Distance,
            "power" => Self::Power,
            path => Self::Path(path.to_string()),
        })
    }

    /// The objective in the run's `report` (`part` = `sim` or `theory`
    /// for report.json; the theory report has only `theory`). None where the
    /// report holds null (a quantity undefined for this point); an error
    /// where the path names no number.
    pub fn value(&self, report: &Value, part: &str) -> Result<Option<f64>, String> {
        let w = |field: &str| format!("worms[0].{part}.{field}");
        match self {
            Self::Speed => number(report, &w("mean_speed")),
            Self::Distance => number(report, &w("distance")),
            Self::Power => Ok(actuator_power(report, part)?.map(|p| -p)),
            Self::Efficiency => {
                let speed = number(report, &w("mean_speed"))?;
                Ok(speed.zip(actuator_power(report, part)?).map(|(v, p)| v / p))
            }
            Self::Path(path) => number(report, path),
        }
    }

    /// Where the model cannot give this objective, why.
    pub fn check_model(&self, model: Model) -> Result<(), String> {
        match (self, model) {
            (Self::Efficiency | Self::Power, Model::Theory) => Err(format!(
                "--objective {}: the theory alone has no power balance; use --model sim",
                self.name()
            )),
            (Self::Distance, Model::Theory) => Err(
                "--objective distance: the theory gives the mean speed over whole periods, not a distance; use speed, or --model sim".into(),
            ),
            _ => Ok(()),
        }
    }

    /// As given on the command line.
    pub fn name(&self) -> &str {
        match self {
            Self::Speed => "speed",
            Self::Efficiency => "efficiency",
            Self::Distance => "distance",
            Self::Power => "power",
            Self::Path(p) => p,
        }
    }
}

/// ⟨P_a⟩ of worm 0: `sim.power.actuator`, or the theory's `actuator_power`.
fn actuator_power(report: &Value, part: &str) -> Result<Option<f64>, String> {
    match part {
        "sim" => number(report, "worms[0].sim.power.actuator"),
        _ => number(report, "worms[0].theory.actuator_power"),
    }
}

/// The number at `path` (`a.b[2].c`) in `report`: None for null, an error
/// for a missing field or one that holds no number.
pub fn number(report: &Value, path: &str) -> Result<Option<f64>, String> {
    let value =
        lookup(report, path).ok_or_else(|| format!("`{path}` is not a field of the report"))?;
    match value {
        Value::Null => Ok(None),
        Value::Number(n) => Ok(n.as_f64()),
        other => Err(format!(
            "`{path}` holds {}, not a number",
            match other {
                Value::Bool(_) => "true or false",
                Value::String(_) => "text",
                Value::Array(_) => "a list",
                _ => "an object",
            }
        )),
    }
}

/// The value at a dotted path with `[i]` list indices.
fn lookup<'a>(mut value: &'a Value, path: &str) -> Option<&'a Value> {
    for part in path.split('.') {
        let (name, indices) = part
            .split_once('[')
            .map_or((part, ""), |(n, rest)| (n, rest));
        if !name.is_empty() {
            value = value.get(name)?;
        }
        for index in indices.split('[').filter(|s| !s.is_empty()) {
            value = value.get(index.strip_suffix(']')?.parse::<usize>().ok()?)?;
        }
    }
    Some(value)
}
