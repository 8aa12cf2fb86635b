//! Drive cycles: speed traces (t_i, v_i) and the per-step quantities of docs/model.md section 3.

use crate::error::{Error, Result};

/// A validated drive cycle: time strictly increasing, speed finite and non-negative,
/// at least two samples; optional road grade ψ in radians (default level).
#[derive(Debug, Clone, PartialEq)]
pub struct Cycle {
    pub name: String,
    pub time_s: Vec<f64>,
    pub speed_mps: Vec<f64>,
    pub grade_rad: Vec<f64>,
    /// the engine starts the cycle cold, soaked like FTP-75's first bag (40 CFR 86.132:
    /// 12 to 36 hours at 20–30 °C); the fuel model then adds its warm-up ([`crate::vehicle::engine`])
    pub cold_start: bool,
}

/// The step quantities of docs/model.md section 3, one entry per step i = 1..N, structure of
/// arrays so a kernel streams them.
#[derive(Debug, Clone, PartialEq)]
pub struct Steps {
    /// dt_i = t_i − t_{i−1}
    pub dt_s: Vec<f64>,
    /// a_i = (v_i − v_{i−1}) / dt_i
    pub accel_mps2: Vec<f64>,
    /// Δx_i = ½ (v_i + v_{i−1}) dt_i
    pub dx_m: Vec<f64>,
    /// v̄_i = Δx_i / dt_i
    pub vbar_mps: Vec<f64>,
    /// ψ_i, the grade of the step (that of its end sample)
    pub grade_rad: Vec<f64>,
    /// the cycle's [`Cycle::cold_start`]
    pub cold_start: bool,
}

impl Steps {
    pub fn len(&self) -> usize {
        self.dt_s.len()
    }
    pub fn is_empty(&self) -> bool {
        self.dt_s.is_empty()
    }
}

/// Units a speed column may come in; the value is the factor to m/s.
/// What a road vehicle's trace can hold (bounds a cycle is checked against): faster than
/// 150 m/s (540 km/h) no road car goes; steps from 1 ms to an hour; a week at most in all,
/// with times below 1e7 s.
pub const MAX_SPEED_MPS: f64 = 150.0;
pub const MIN_STEP_S: f64 = 1e-3;
pub const MAX_STEP_S: f64 = 3600.0;
pub const MAX_DURATION_S: f64 = 7.0 * 86400.0;
pub const MAX_TIME_S: f64 = 1e7;
/// The time scale of the vehicle's motion: a trace sampled finer is averaged to it
/// ([`Cycle::motion_speed_mps`]), s.
pub const MOTION_WINDOW_S: f64 = 1.0;

/// The columns a cycle CSV may have.
const KNOWN_COLUMNS: [&str; 5] = ["time_s", "speed_mps", "speed_kmh", "speed_mph", "grade_rad"];

const SPEED_COLUMNS: [(&str, f64); 3] = [
    ("speed_mps", 1.0),
    ("speed_kmh", 1.0 / 3.6),
    ("speed_mph", crate::units::MPS_PER_MPH),
];

impl Cycle {
    /// Builds a cycle from arrays, checking the rules of docs/model.md section 3.
    pub fn new(
        name: &str,
        time_s: Vec<f64>,
        speed_mps: Vec<f64>,
        grade_rad: Option<Vec<f64>>,
    ) -> Result<Self> {
        let bad = |message: String| Error::InvalidCycle {
            source_name: name.to_string(),
            message,
        };
        if time_s.len() != speed_mps.len() {
            return Err(bad(format!(
                "time_s has {} samples but speed_mps has {}",
                time_s.len(),
                speed_mps.len()
            )));
        }
        if time_s.len() < 2 {
            return Err(bad(format!(
                "needs at least two samples, got {}",
                time_s.len()
            )));
        }
        let grade_rad = grade_rad.unwrap_or_else(|| vec![0.0; time_s.len()]);
        if grade_rad.len() != time_s.len() {
            return Err(bad(format!(
                "grade_rad has {} samples but time_s has {}",
                grade_rad.len(),
                time_s.len()
            )));
        }
        for (i, (&t, (&v, &g))) in time_s
            .iter()
            .zip(speed_mps.iter().zip(grade_rad.iter()))
            .enumerate()
        {
            if !t.is_finite() {
                return Err(bad(format!("sample {i}: time_s {t} is not finite")));
            }
            if i > 0 && t <= time_s[i - 1] {
                return Err(bad(format!(
                    "sample {i}: time_s {t} does not increase (previous {})",
                    time_s[i - 1]
                )));
            }
            if !v.is_finite() || v < 0.0 {
                return Err(bad(format!(
                    "sample {i}: speed {v} m/s must be finite and >= 0"
                )));
            }
            if v > MAX_SPEED_MPS {
                return Err(bad(format!("sample {i}: speed {v} m/s is above {MAX_SPEED_MPS} m/s, faster than a road vehicle")));
            }
            if t.abs() > MAX_TIME_S {
                return Err(bad(format!("sample {i}: time_s {t} is beyond ±{MAX_TIME_S:e} s")));
            }
            if i > 0 {
                let dt = t - time_s[i - 1];
                if !(MIN_STEP_S..=MAX_STEP_S).contains(&dt) {
                    return Err(bad(format!("sample {i}: a step of {dt} s; steps must be {MIN_STEP_S} s to {MAX_STEP_S} s")));
                }
            }
            if !g.is_finite() || g.abs() >= std::f64::consts::FRAC_PI_2 {
                return Err(bad(format!(
                    "sample {i}: grade_rad {g} must be finite and within ±π/2"
                )));
            }
        }
        let duration = time_s[time_s.len() - 1] - time_s[0];
        if duration > MAX_DURATION_S {
            return Err(bad(format!("lasts {duration} s, more than a week ({MAX_DURATION_S} s)")));
        }
        Ok(Cycle {
            name: name.to_string(),
            time_s,
            speed_mps,
            grade_rad,
            cold_start: false,
        })
    }

    /// Parses CSV text with a header naming `time_s` and one of `speed_mps`, `speed_kmh`,
    /// `speed_mph`, and optionally `grade_rad`. Errors name the file line and the value.
    pub fn from_csv_str(name: &str, text: &str) -> Result<Self> {
        Self::from_csv_columns(name, text, None)
    }

    /// As [`Cycle::from_csv_str`], with the file's own column names mapped to those names
    /// (a measured trace's `Time[s]` → `time_s`, `Dyno_Spd[mph]` → `speed_mph`); with a
    /// mapping, the file's other columns are ignored, and a mapped column it lacks is an
    /// error.
    pub fn from_csv_columns(name: &str, text: &str, columns: Option<&[(String, String)]>) -> Result<Self> {
        let bad = |message: String| Error::InvalidCycle {
            source_name: name.to_string(),
            message,
        };
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        let file_headers = reader
            .headers()
            .map_err(|e| bad(format!("cannot read the header: {e}")))?
            .clone();
        let headers = named_columns(&file_headers, columns).map_err(bad)?;
        let col = |n: &str| headers.iter().position(|h| h == n);
        let t_col = col("time_s").ok_or_else(|| {
            bad(format!(
                "missing column time_s (header: {})",
                headers.iter().collect::<Vec<_>>().join(",")
            ))
        })?;
        let (v_col, factor) = SPEED_COLUMNS
            .iter()
            .find_map(|(n, f)| col(n).map(|c| (c, *f)))
            .ok_or_else(|| {
                bad(format!(
                    "missing speed column: one of speed_mps, speed_kmh, speed_mph (header: {})",
                    headers.iter().collect::<Vec<_>>().join(",")
                ))
            })?;
        let g_col = col("grade_rad");
        let (mut t, mut v, mut g) = (Vec::new(), Vec::new(), Vec::new());
        for record in reader.records() {
            let record = record.map_err(|e| bad(format!("malformed CSV: {e}")))?;
            let line = record.position().map_or(0, |p| p.line());
            let field = |c: usize, what: &str| -> Result<f64> {
                let raw = record.get(c).unwrap_or("");
                raw.parse::<f64>()
                    .map_err(|_| bad(format!("line {line}: {what} {raw:?} is not a number")))
            };
            let ti = field(t_col, "time_s")?;
            let vi = field(v_col, headers.get(v_col).unwrap_or("speed"))?;
            if !ti.is_finite() {
                return Err(bad(format!("line {line}: time_s {ti} is not finite")));
            }
            if let Some(&prev) = t.last() {
                if ti <= prev {
                    return Err(bad(format!(
                        "line {line}: time_s {ti} does not increase (previous {prev})"
                    )));
                }
            }
            if !vi.is_finite() || vi < 0.0 {
                return Err(bad(format!(
                    "line {line}: {} {vi} must be finite and >= 0",
                    headers.get(v_col).unwrap_or("speed")
                )));
            }
            t.push(ti);
            v.push(vi * factor);
            if let Some(gc) = g_col {
                g.push(field(gc, "grade_rad")?);
            }
        }
        Cycle::new(name, t, v, g_col.map(|_| g))
    }

    /// This cycle, started with a cold engine or not.
    pub fn with_cold_start(self, cold_start: bool) -> Self {
        Cycle { cold_start, ..self }
    }

    pub fn duration_s(&self) -> f64 {
        self.time_s[self.time_s.len() - 1] - self.time_s[0]
    }

    /// Trapezoidal distance Σ ½ (v_i + v_{i−1}) dt_i over the vehicle's motion (docs/model.md
    /// section 3).
    pub fn distance_m(&self) -> f64 {
        self.steps().dx_m.iter().sum()
    }

    /// The speeds the model runs on (docs/model.md section 3, the vehicle's motion): the
    /// trace's own where its median step is [`MOTION_WINDOW_S`] or longer; where it is
    /// finer, each sample the mean of the trace (linear between samples) over
    /// [t_i − h, t_i + h] clipped to the trace, h = ½ (1 s − median step), so that a sample
    /// and its window span about a second. A driver on the dynamometer follows the trace
    /// within ±2 mph and ±1 s (40 CFR 86.115-78(c)), and a logger's sub-second steps hold
    /// its speed quantum (0.1 mph in the ADVISOR refuse traces: 0.45 m/s² in 0.1 s), not
    /// motion a vehicle makes; unsmoothed, each quantum reads as a burst of traction and one
    /// of braking. The mean keeps the distance (up to the clipped ends).
    pub fn motion_speed_mps(&self) -> std::borrow::Cow<'_, [f64]> {
        let (t, v) = (&self.time_s, &self.speed_mps);
        let mut dt: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        dt.sort_by(f64::total_cmp);
        let m = dt.len() / 2;
        let median = if dt.len() % 2 == 1 { dt[m] } else { 0.5 * (dt[m - 1] + dt[m]) };
        let h = 0.5 * (MOTION_WINDOW_S - median);
        if h <= 0.0 {
            return std::borrow::Cow::Borrowed(v);
        }
        // ∫ v dt from t_0 to each sample, exact for the piecewise-linear trace
        let mut area = vec![0.0; t.len()];
        for k in 1..t.len() {
            area[k] = area[k - 1] + 0.5 * (v[k] + v[k - 1]) * (t[k] - t[k - 1]);
        }
        let integral = |x: f64| {
            let k = t.partition_point(|&tk| tk <= x).clamp(1, t.len() - 1) - 1;
            let (d, slope) = (x - t[k], (v[k + 1] - v[k]) / (t[k + 1] - t[k]));
            area[k] + d * (v[k] + 0.5 * slope * d)
        };
        let (first, last) = (t[0], t[t.len() - 1]);
        let mean = t
            .iter()
            .map(|&ti| {
                let (a, b) = ((ti - h).max(first), (ti + h).min(last));
                ((integral(b) - integral(a)) / (b - a)).max(0.0)
            })
            .collect();
        std::borrow::Cow::Owned(mean)
    }

    /// The per-step quantities of docs/model.md section 3, over the vehicle's motion
    /// ([`Cycle::motion_speed_mps`]).
    pub fn steps(&self) -> Steps {
        let speed = self.motion_speed_mps();
        let n = self.time_s.len() - 1;
        let mut s = Steps {
            dt_s: Vec::with_capacity(n),
            accel_mps2: Vec::with_capacity(n),
            dx_m: Vec::with_capacity(n),
            vbar_mps: Vec::with_capacity(n),
            grade_rad: Vec::with_capacity(n),
            cold_start: self.cold_start,
        };
        for i in 1..=n {
            let dt = self.time_s[i] - self.time_s[i - 1];
            let (v0, v1) = (speed[i - 1], speed[i]);
            let dx = 0.5 * (v0 + v1) * dt;
            s.dt_s.push(dt);
            s.accel_mps2.push((v1 - v0) / dt);
            s.dx_m.push(dx);
            s.vbar_mps.push(dx / dt);
            s.grade_rad.push(self.grade_rad[i]);
        }
        s
    }

    /// Kinetic energy per kg the engine must add, Σ ½ max(0, v_i² − v_{i−1}²)
    /// (thesis eq. 5.3 divided by the mass, over the motion), J/kg.
    pub fn positive_ke_per_kg(&self) -> f64 {
        self.motion_speed_mps()
            .windows(2)
            .map(|w| 0.5 * (w[1] * w[1] - w[0] * w[0]).max(0.0))
            .sum()
    }

    /// Kinetic energy per kg thrown away in braking, Σ ½ max(0, v_{i−1}² − v_i²)
    /// (thesis eq. 5.4 divided by the mass, over the motion), J/kg.
    pub fn braking_ke_per_kg(&self) -> f64 {
        self.motion_speed_mps()
            .windows(2)
            .map(|w| 0.5 * (w[0] * w[0] - w[1] * w[1]).max(0.0))
            .sum()
    }
}


/// The columns of a cycle file by the names the model reads: the file's own, or mapped by
/// `columns` (from the file's name to one of [`KNOWN_COLUMNS`]; an unmapped column named
/// "", read by no one); each known at most once, one speed column at most. An error says
/// which, with the file's header.
fn named_columns(file_headers: &csv::StringRecord, columns: Option<&[(String, String)]>) -> std::result::Result<csv::StringRecord, String> {
    let header = || file_headers.iter().collect::<Vec<_>>().join(",");
    let headers: csv::StringRecord = match columns {
        None => file_headers.clone(),
        Some(map) => {
            if let Some((from, _)) = map.iter().find(|(from, _)| !file_headers.iter().any(|h| h == from)) {
                return Err(format!("no column {from:?} to map (header: {})", header()));
            }
            if let Some((_, to)) = map.iter().find(|(_, to)| !KNOWN_COLUMNS.contains(&to.as_str())) {
                return Err(format!("cannot map a column to {to:?} (known: {})", KNOWN_COLUMNS.join(", ")));
            }
            file_headers.iter().map(|h| map.iter().find(|(from, _)| from == h).map_or("", |(_, to)| to.as_str())).collect()
        }
    };
    if let Some(h) = headers.iter().find(|h| !h.is_empty() && !KNOWN_COLUMNS.contains(h)) {
        return Err(format!("unknown column {h:?} (known: {}; header: {})", KNOWN_COLUMNS.join(", "), header()));
    }
    if let Some(h) = headers.iter().enumerate().find(|(i, h)| !h.is_empty() && headers.iter().take(*i).any(|x| x == *h)).map(|x| x.1) {
        return Err(format!("column {h} given twice (header: {})", header()));
    }
    let speeds: Vec<&str> = SPEED_COLUMNS.iter().map(|c| c.0).filter(|c| headers.iter().any(|h| h == *c)).collect();
    if speeds.len() > 1 {
        return Err(format!("two speed columns ({}): give one", speeds.join(", ")));
    }
    Ok(headers)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_motion_of_a_fine_trace_is_its_mean_over_about_a_second() {
        // a 1 Hz trace is its own motion, untouched
        let coarse = Cycle::new("c", vec![0.0, 1.0, 2.0], vec![0.0, 3.0, 0.0], None).unwrap();
        assert!(matches!(coarse.motion_speed_mps(), std::borrow::Cow::Borrowed(_)));
        // 10 Hz, v = t: h = ½ (1 − 0.1) = 0.45 s; inside, the mean of a line is its middle
        // value; at t = 0 the window is [0, 0.45], mean 0.225
        let t: Vec<f64> = (0..=20).map(|i| i as f64 / 10.0).collect();
        let fine = Cycle::new("f", t.clone(), t.clone(), None).unwrap();
        let m = fine.motion_speed_mps();
        assert!((m[0] - 0.225).abs() < 1e-12 && (m[10] - 1.0).abs() < 1e-12 && (m[20] - 1.775).abs() < 1e-12);
        // a stop in the trace: the mean of 0 over its window, and never below 0
        let stop = Cycle::new("s", t.clone(), t.iter().map(|&x| (1.0 - x).max(0.0)).collect(), None).unwrap();
        assert!(stop.motion_speed_mps().iter().all(|&v| v >= 0.0));
        assert_eq!(stop.motion_speed_mps()[20], 0.0);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig { cases: 2000, ..Default::default() })]
        /// Untrusted text never panics the parser: a cycle that keeps the bounds, or an error.
        #[test]
        fn any_text_is_a_cycle_or_an_error(text in "(time_s|speed_mps|speed_kmh|grade_rad|x|,|\\n|[0-9.eE+-]{0,6}|nan|inf| |#|\"){0,40}") {
            if let Ok(c) = Cycle::from_csv_str("fuzz", &text) {
                proptest::prop_assert!(c.speed_mps.iter().all(|v| (0.0..=MAX_SPEED_MPS).contains(v)));
                proptest::prop_assert!(c.time_s.windows(2).all(|w| w[1] - w[0] >= MIN_STEP_S));
            }
        }
    }

    #[test]
    fn refuses_what_no_road_vehicle_drives() {
        let err = |text: &str| Cycle::from_csv_str("t", text).unwrap_err().to_string();
        assert!(err("time_s,speed_mps,grade_deg\n0,0,1\n1,1,1\n").contains("unknown column \"grade_deg\""));
        assert!(err("time_s,time_s,speed_mps\n0,0,0\n1,1,1\n").contains("given twice"));
        assert!(err("time_s,speed_kmh,speed_mps\n0,0,0\n1,1,1\n").contains("two speed columns"));
        assert!(err("time_s,speed_mps\n0,0\n1,1e20\n").contains("faster than a road vehicle"));
        assert!(err("time_s,speed_mps\n0,0\n1e-300,1\n").contains("a step of"));
        assert!(err("time_s,speed_mps\n0,0\n1e300,1\n").contains("beyond"));
        let week = "time_s,speed_mps\n0,0\n3600,1\n".to_string()
            + &(2..200).map(|i| format!("{},1\n", i * 3600)).collect::<String>();
        assert!(err(&week).contains("more than a week"));
    }

    #[test]
    fn parses_units_and_rejects_bad_rows() {
        let c = Cycle::from_csv_str("t", "time_s,speed_kmh\n0,0\n1,36\n2,0\n").unwrap();
        assert!((c.speed_mps[1] - 10.0).abs() < 1e-12);
        let e = Cycle::from_csv_str("t", "time_s,speed_mps\n0,0\n0,1\n").unwrap_err();
        assert!(e.to_string().contains("line 3"), "{e}");
        let e = Cycle::from_csv_str("t", "time_s,speed_mps\n0,0\n1,-1\n").unwrap_err();
        assert!(e.to_string().contains("-1"), "{e}");
        let e = Cycle::from_csv_str("t", "time_s,speed_mps\n0,0\n1,nan\n").unwrap_err();
        assert!(e.to_string().contains("NaN"), "{e}");
        let e = Cycle::from_csv_str("t", "time_s,grade_rad\n0,0\n1,0\n").unwrap_err();
        assert!(e.to_string().contains("missing speed column"), "{e}");
        let e = Cycle::from_csv_str("t", "time_s,speed_mps\n0,0\n").unwrap_err();
        assert!(e.to_string().contains("at least two"), "{e}");
    }

    #[test]
    fn steps_follow_section_3() {
        let c = Cycle::new("t", vec![0.0, 2.0, 3.0], vec![0.0, 4.0, 2.0], None).unwrap();
        let s = c.steps();
        assert_eq!(s.dt_s, vec![2.0, 1.0]);
        assert_eq!(s.accel_mps2, vec![2.0, -2.0]);
        assert_eq!(s.dx_m, vec![4.0, 3.0]);
        assert_eq!(s.vbar_mps, vec![2.0, 3.0]);
        assert_eq!(c.positive_ke_per_kg(), 8.0);
        assert_eq!(c.braking_ke_per_kg(), 6.0);
    }
}
