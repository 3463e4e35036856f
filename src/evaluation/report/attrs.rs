//! The run-up summary as the attributes of `/summary` in HDF5 (SPEC §7).

use super::*;

impl RunUpSummary {
    /// The attributes of `/summary` (SPEC §7): `verdict`, the criteria, then per order, point
    /// and axis `order<k>.<point>.<axis>.<figure>`, per stage `<absorber>.<k>.<figure>`, per
    /// foundation axis `foundation.<axis>.<figure>`. Missing figures (no window) are NaN.
    pub fn attrs(&self) -> Vec<(String, AttrValue)> {
        let mut v: Vec<(String, AttrValue)> = vec![
            ("verdict".into(), self.verdict().into()),
            ("level_reference".into(), self.levels.describe().into()),
            (
                "velocity".into(),
                "tracked order velocity amplitude as RMS, mm/s".into(),
            ),
            (
                "window_rev".into(),
                AttrValue::U64(u64::from(self.evaluation.window_rev)),
            ),
            ("windows".into(), AttrValue::U64(self.windows)),
            (
                "orders".into(),
                self.orders
                    .iter()
                    .map(|o| o.order.to_string())
                    .collect::<Vec<_>>()
                    .join(",")
                    .into(),
            ),
            (
                "zones_mm_s".into(),
                format!("{:?}", self.evaluation.zones_mm_s).into(),
            ),
        ];
        if let Some((lo, hi)) = self.evaluation.band_hz {
            v.push(("band_lo_hz".into(), lo.into()));
            v.push(("band_hi_hz".into(), hi.into()));
        }
        if let Some(l) = self.evaluation.limit_db {
            v.push(("limit_db".into(), l.into()));
        }
        if let Some(l) = self.evaluation.passage_limit_db {
            v.push(("passage_limit_db".into(), l.into()));
        }
        v.push((
            "operating_source".into(),
            match self.operating {
                OperatingSource::Holds { .. } => "holds",
                OperatingSource::Ramp => "ramp",
                OperatingSource::Unsettled { .. } => "unsettled",
            }
            .into(),
        ));
        match self.operating {
            OperatingSource::Holds {
                settled_from_s: Some(t),
            }
            | OperatingSource::Unsettled { settle_s: t } => {
                v.push(("settled_from_s".into(), t.into()));
            }
            _ => {}
        }
        for (i, g) in self.segments.iter().enumerate() {
            let k = format!("segment{i}");
            let seg = &g.segment;
            v.push((format!("{k}.kind"), seg.kind.name().into()));
            v.push((format!("{k}.t_start_s"), seg.t0.into()));
            v.push((format!("{k}.t_end_s"), seg.t1.into()));
            v.push((format!("{k}.speed_start_hz"), seg.f0.into()));
            v.push((format!("{k}.speed_end_hz"), seg.f1.into()));
            v.push((format!("{k}.windows"), AttrValue::U64(g.windows)));
            let (lo, hi) = g.covered_hz.unwrap_or((f64::NAN, f64::NAN));
            v.push((format!("{k}.covered_lo_hz"), lo.into()));
            v.push((format!("{k}.covered_hi_hz"), hi.into()));
            if let Some((p, name)) = &g.peak_level_db {
                v.push((format!("{k}.peak_level_db"), p.value.into()));
                v.push((format!("{k}.peak_level_time_s"), p.t.into()));
                v.push((format!("{k}.peak_level_channel"), name.clone().into()));
            }
        }
        for (key, named) in [("switch_on", &self.switch_on), ("passage", &self.passage)] {
            if let Some((p, name)) = named {
                v.push((format!("{key}_peak_level_db"), p.value.into()));
                v.push((format!("{key}_peak_level_db_speed_hz"), p.speed_hz.into()));
                v.push((format!("{key}_peak_level_db_time_s"), p.t.into()));
                v.push((format!("{key}_peak_channel"), name.clone().into()));
            }
        }
        if let (Some((p, _)), Some(l)) = (&self.passage, self.evaluation.passage_limit_db) {
            v.push(("passage_margin_db".into(), (l - p.value).into()));
        }
        if let Some(c) = &self.coverage {
            v.push(("covered_hz".into(), c.covered_text().into()));
            v.push(("uncovered_hz".into(), c.uncovered_text().into()));
            if let Some(m) = &c.steady_state_max {
                v.push(("uncovered_steady_state_max_db".into(), m.level_db.into()));
                v.push((
                    "uncovered_steady_state_max_speed_hz".into(),
                    m.speed_hz.into(),
                ));
                v.push((
                    "uncovered_steady_state_max_channel".into(),
                    format!("order{} {}", m.order, m.channel).into(),
                ));
            }
        }
        if let Some((lo, hi)) = self.overall_range_hz {
            v.push(("overall_range_lo_hz".into(), lo.into()));
            v.push(("overall_range_hi_hz".into(), hi.into()));
        }
        let peak = |v: &mut Vec<(String, AttrValue)>, key: String, p: Option<Peak>| {
            let p = p.unwrap_or(Peak {
                value: f64::NAN,
                speed_hz: f64::NAN,
                t: f64::NAN,
            });
            v.push((key.clone(), p.value.into()));
            v.push((format!("{key}_speed_hz"), p.speed_hz.into()));
            v.push((format!("{key}_time_s"), p.t.into()));
        };
        for o in &self.orders {
            for a in &o.axes {
                let k = format!("order{}.{}", o.order, a.name());
                peak(&mut v, format!("{k}.peak_level_db"), a.level_db);
                peak(&mut v, format!("{k}.peak_velocity_mm_s"), a.velocity_mm_s);
                if self.banded() {
                    peak(&mut v, format!("{k}.band_peak_level_db"), a.band_level_db);
                    peak(
                        &mut v,
                        format!("{k}.band_peak_velocity_mm_s"),
                        a.band_velocity_mm_s,
                    );
                }
                if let Some(m) = a.margin_db {
                    v.push((format!("{k}.margin_db"), m.into()));
                }
                peak(
                    &mut v,
                    format!("{k}.operating_level_db"),
                    a.operating_level_db,
                );
            }
        }
        for a in &self.overall {
            let k = a.name();
            peak(
                &mut v,
                format!("{k}.overall_velocity_mm_s"),
                a.velocity_mm_s,
            );
            peak(&mut v, format!("{k}.overall_level_db"), a.level_db);
            peak(
                &mut v,
                format!("{k}.run_overall_velocity_mm_s"),
                a.run_velocity_mm_s,
            );
            if let Some(z) = a.zone {
                v.push((format!("{k}.zone"), z.to_string().into()));
            }
        }
        for (list, prefix, what) in [
            (&self.strokes, "", "stroke_m"),
            (&self.foundation, "foundation.", "force_n"),
        ] {
            for e in list {
                let k = format!("{prefix}{}", e.name);
                peak(&mut v, format!("{k}.max_{what}"), e.max);
                for (o, t) in self.orders.iter().zip(&e.tracked) {
                    peak(&mut v, format!("order{}.{k}.tracked_{what}", o.order), *t);
                }
                if let Some(c) = e.clearance_m {
                    v.push((format!("{k}.clearance_m"), c.into()));
                }
                if let Some(m) = e.margin_m() {
                    v.push((format!("{k}.stroke_margin_m"), m.into()));
                }
            }
        }
        if let Some(a) = &self.accuracy {
            v.extend(a.attrs(self)); // issue 19 point 4
        }
        if let Some(s) = &self.shock {
            v.extend(s.attrs());
        }
        v
    }
}
