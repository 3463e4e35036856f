//! What a state shows: the step's signals ([`StepSignals`]: `q`, `v`, `a`, every material's
//! memory integral `W_0 y_{n+1} + H_{n+1}` and the foundation motions) and the written row
//! (SPEC §6 layout: time, speed, phase, the body, the absorbers, the observed points and the
//! derived channels), each combined over the levels of the extrapolated scheme with its
//! weights; and the channels and their map onto the signals.

use super::memory::memory_integral;
use super::{Integrator, State, StepSignals};
use crate::channel::Channel;
use crate::model::Coordinate;
use crate::time::foundation::FoundationDrive;

impl Integrator<'_> {
    /// The trace without the support forces, foundation forces and strokes: the state and the
    /// observed points only (the plain trace the benchmarks compare against).
    pub fn without_derived(mut self) -> Self {
        self.derived = None;
        self.row = vec![0.0; crate::time::trace::channel_list(self.model, None).len()];
        self.finer = std::mem::take(&mut self.finer)
            .into_iter()
            .map(Integrator::without_derived)
            .collect();
        self
    }

    /// The channels of a written row, in order (SPEC §6 layout).
    pub fn channels(&self) -> Vec<Channel> {
        crate::time::trace::channel_list(self.model, self.derived.as_ref())
    }

    /// Per channel of a written row ([`Self::channels`]), its combination of the step's
    /// signals ([`StepSignals::basis`]): `(basis index, coefficient)`; empty for time, speed
    /// and phase (given in [`StepSignals`] themselves).
    pub fn trace_map(&self) -> Vec<Vec<(usize, f64)>> {
        crate::time::trace::trace_map(
            self.model,
            &self.body_index,
            &self.observed,
            self.derived.as_ref(),
        )
    }

    /// The step's signals into the internal buffer (combined over the levels of the
    /// extrapolated scheme).
    pub(super) fn fill_basis(&mut self, s: &State) -> StepSignals<'_> {
        self.own_basis(s);
        if let Some(e) = &self.extrapolation {
            let w = e.weights();
            self.basis.iter_mut().for_each(|b| *b *= w[0]);
            for ((fi, fs), wi) in self.finer.iter_mut().zip(&s.finer).zip(&w[1..]) {
                fi.own_basis(fs);
                for (b, x) in self.basis.iter_mut().zip(&fi.basis) {
                    *b += wi * x;
                }
            }
        }
        let (speed_hz, phase_rad) = self.rotor.at(s.t);
        StepSignals {
            t: s.t,
            speed_hz,
            phase_rad,
            basis: &self.basis,
        }
    }

    /// This level's own step signals into its buffer.
    fn own_basis(&mut self, s: &State) {
        let n = s.q.len();
        self.basis[..n].copy_from_slice(s.q.as_slice());
        self.basis[n..2 * n].copy_from_slice(s.v.as_slice());
        self.basis[2 * n..3 * n].copy_from_slice(s.a.as_slice());
        let mut at = 3 * n;
        for m in &self.memories {
            let r = m.y.len();
            memory_integral(m, &self.input, &mut self.basis[at..at + r]);
            at += r;
        }
        if let Some(d) = &self.foundation {
            self.basis[at..].copy_from_slice(d.signals());
        }
    }

    /// The foundation motions' step signals `[u; u̇; ü; R_1 ∗ u; …]` as the last step used them
    /// (empty without `[[base]]`; the crate-private `time::foundation`).
    pub fn foundation_signals(&self) -> &[f64] {
        self.foundation
            .as_ref()
            .map_or(&[][..], FoundationDrive::signals)
    }

    /// The memory integral `∫₀ᵗ R_m(t−τ) y_m(τ) dτ = W_0 y_{n+1} + H_{n+1}` of material `m` in
    /// its reduced coordinates, exactly as the last step used it (zero before the first).
    pub fn memory_integral(&self, m: usize, out: &mut [f64]) {
        memory_integral(&self.memories[m], &self.input, out);
    }

    /// The output row of a state, into the internal buffer (combined over the levels of the
    /// extrapolated scheme; time, speed and phase are the coarse step's own).
    pub(super) fn fill_row(&mut self, s: &State) -> &[f64] {
        self.own_row(s);
        if let Some(e) = &self.extrapolation {
            let w = e.weights();
            self.row[3..].iter_mut().for_each(|x| *x *= w[0]);
            for ((fi, fs), wi) in self.finer.iter_mut().zip(&s.finer).zip(&w[1..]) {
                fi.own_row(fs);
                for (x, y) in self.row[3..].iter_mut().zip(&fi.row[3..]) {
                    *x += wi * y;
                }
            }
        }
        &self.row
    }

    /// This level's own output row, into its buffer.
    fn own_row(&mut self, s: &State) {
        let model = self.model;
        let mut k = 0;
        let mut put = |x: f64, row: &mut Vec<f64>| {
            row[k] = x;
            k += 1;
        };
        let row = &mut self.row;
        let (speed, phase) = self.rotor.at(s.t);
        put(s.t, row);
        put(speed, row);
        put(phase, row);
        for vec in [&s.q, &s.v, &s.a] {
            for d in 0..6 {
                put(self.body_index[d].map_or(0.0, |i| vec[i]), row);
            }
        }
        for (i, c) in model.coordinates.iter().enumerate() {
            if let Coordinate::AbsorberMass { .. } = c {
                put(s.q[i], row);
            }
        }
        for o in &self.observed {
            for vec in [s.q.as_slice(), s.v.as_slice(), s.a.as_slice()] {
                for b in o {
                    put(b.iter().map(|&(c, x)| x * vec[c]).sum(), row);
                }
            }
        }
        if let Some(d) = &mut self.derived {
            let (memories, input) = (&self.memories, &self.input);
            let base = self
                .foundation
                .as_ref()
                .map_or(&[][..], FoundationDrive::signals);
            d.evaluate_from(
                |m, out| memory_integral(&memories[m], input, out),
                s,
                base,
                &mut row[k..],
            );
        }
    }
}
