//! The compared channels of a cross-validation and the per-channel error (SPEC §4).
//!
//! # Channels
//!
//! Every kept body coordinate, every absorber mass, every observed point along x, y, z
//! (displacement), every support element (one support, one body axis: the force it puts on the
//! foundation), the foundation total along each body axis with a support, and every absorber
//! stroke. Frequency domain (`e^{−iωt}`), with `Δ_e = b_eᵀ Q`:
//! * coordinates `Q_i`; observed point `B(r) Q` per axis; stroke of stage k `−b_eᵀ Q`
//!   (`s_k − s_{k−1}`, `s_0 = nᵀB(p) Q_body`);
//! * support force `(c0_e [1 − F_m(ω)] − iω d_e) Δ_e`; foundation = Σ over supports per axis.
//!
//! The time domain samples the same channels from the state and, for the forces, the memory
//! integral the step used ([`crate::time::DerivedQuantities`]).
//!
//! # Kinds and the error
//!
//! Channels are grouped in kinds of one physical quantity: body translations (m), body
//! rotations (rad), absorber-mass displacements (m), observed-point displacements (m), support
//! forces (N), foundation forces (N) and absorber strokes (m). The error of channel j at order
//! k is judged as an engineer reads a curve:
//!
//! `e_jk = |Q_time − Q_freq| / max(|Q_freq|, 1e−3 · A_kind)`,
//!
//! `A_kind` the largest frequency-domain amplitude of a channel of the same kind at that speed
//! (over every order). So every channel within 60 dB of the largest of its kind is compared
//! relative to itself — antiresonances included — and only the far-down floor is relative.
//! A kind with no response at all (`A_kind = 0`, e.g. rotations a symmetric load cannot
//! excite) is compared to `1e−9` of the largest amplitude of the same units, so at the default
//! tolerance its channels agree while their round-off stays below `1e−12` of that.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::channel::Channel;
use crate::model::{Coordinate, ElementKind, Model, BODY_DOFS};
use crate::time::{DerivedQuantities, Integrator, State};

/// The floor of the error's denominator, relative to the largest channel of the kind (60 dB).
pub const KIND_FLOOR: f64 = 1e-3;

/// A kind of channel: one physical quantity, compared against its own largest amplitude.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ChannelKind {
    /// Body translations x, y, z (m).
    BodyTranslation,
    /// Body rotations rx, ry, rz (rad).
    BodyRotation,
    /// Absorber-mass displacements (m).
    AbsorberMass,
    /// Observed-point displacements (m).
    ObservedPoint,
    /// Support forces on the foundation, one per support and axis (N).
    SupportForce,
    /// Foundation totals per body axis (N).
    FoundationForce,
    /// Absorber strokes (m).
    Stroke,
}

impl ChannelKind {
    /// Every kind, in table order.
    pub const ALL: [ChannelKind; 7] = [
        ChannelKind::BodyTranslation,
        ChannelKind::BodyRotation,
        ChannelKind::AbsorberMass,
        ChannelKind::ObservedPoint,
        ChannelKind::SupportForce,
        ChannelKind::FoundationForce,
        ChannelKind::Stroke,
    ];

    /// Units of the kind's channels.
    pub fn units(self) -> &'static str {
        match self {
            ChannelKind::BodyRotation => "rad",
            ChannelKind::SupportForce | ChannelKind::FoundationForce => "N",
            _ => "m",
        }
    }

    /// The kind in words (table headings).
    pub fn describe(self) -> &'static str {
        match self {
            ChannelKind::BodyTranslation => "body translations",
            ChannelKind::BodyRotation => "body rotations",
            ChannelKind::AbsorberMass => "absorber-mass displacements",
            ChannelKind::ObservedPoint => "observed-point displacements",
            ChannelKind::SupportForce => "support forces",
            ChannelKind::FoundationForce => "foundation forces",
            ChannelKind::Stroke => "absorber strokes",
        }
    }
}

/// `(b_e, c0_e, d_e, hereditary material)` of a support element.
type ForceTerm = (DVector<f64>, f64, f64, Option<usize>);

/// A force channel in the frequency domain: `Σ_e (c0_e [1 − F_m(ω)] − iω d_e) b_eᵀ Q`.
#[derive(Debug, Clone)]
struct ForceRow {
    /// Every summed support element.
    terms: Vec<ForceTerm>,
}

/// The compared channels of a model (module docs).
#[derive(Debug, Clone)]
pub struct Channels {
    /// Name, units and description of every channel.
    pub channels: Vec<Channel>,
    /// The kind of every channel.
    pub kinds: Vec<ChannelKind>,
    /// Rows of the displacement-type channels (coordinates, observed points), `lin × n`.
    linear: DMatrix<f64>,
    /// Support elements, then foundation axes.
    forces: Vec<ForceRow>,
    /// `−b_e` of each stroke.
    strokes: Vec<DVector<f64>>,
}

impl Channels {
    /// The channels of `model` (module docs).
    pub fn new(model: &Model) -> Channels {
        let n = model.dim();
        let mut channels = Vec::new();
        let mut kinds = Vec::new();
        let mut push = |name: String, kind: ChannelKind, long: String| {
            channels.push(Channel::flat(name, kind.units(), long));
            kinds.push(kind);
        };
        let mut rows: Vec<Vec<f64>> = Vec::new();
        for (i, c) in model.coordinates.iter().enumerate() {
            let mut r = vec![0.0; n];
            r[i] = 1.0;
            rows.push(r);
            match c {
                Coordinate::Body(d) => {
                    let dof = BODY_DOFS[*d];
                    let kind = if *d >= 3 {
                        ChannelKind::BodyRotation
                    } else {
                        ChannelKind::BodyTranslation
                    };
                    push(format!("body.{dof}"), kind, format!("body {dof}"));
                }
                Coordinate::AbsorberMass { .. } => push(
                    model.names[i].clone(),
                    ChannelKind::AbsorberMass,
                    format!("absorber mass {}", model.names[i]),
                ),
            }
        }
        for o in &model.observers {
            for (ax, axis) in ["x", "y", "z"].iter().enumerate() {
                push(
                    format!("{}.{axis}", o.name),
                    ChannelKind::ObservedPoint,
                    format!("point {} along {axis}", o.name),
                );
                rows.push((0..n).map(|c| o.map[(ax, c)]).collect());
            }
        }
        let linear = DMatrix::from_fn(rows.len(), n, |r, c| rows[r][c]);
        let mut forces = Vec::new();
        let mut foundation: [Vec<ForceTerm>; 3] = Default::default();
        let mut strokes = Vec::new();
        let mut stroke_names = Vec::new();
        let axis_name = |axis: usize| BODY_DOFS[axis];
        for e in &model.elements {
            let term = (e.b.clone(), e.stiffness, e.damping, e.hereditary);
            match e.kind {
                ElementKind::Support { axis, .. } => {
                    push(
                        format!("{}.force", e.name),
                        ChannelKind::SupportForce,
                        format!("force of support element {} on the foundation", e.name),
                    );
                    foundation[axis].push(term.clone());
                    forces.push(ForceRow { terms: vec![term] });
                }
                ElementKind::AbsorberStage { .. } => {
                    stroke_names.push(e.name.clone());
                    strokes.push(-&e.b);
                }
                ElementKind::Torsion { .. } => {}
            }
        }
        for (axis, terms) in foundation.into_iter().enumerate() {
            if !terms.is_empty() {
                let a = axis_name(axis);
                push(
                    format!("foundation.{a}.force"),
                    ChannelKind::FoundationForce,
                    format!("total force on the foundation along {a}"),
                );
                forces.push(ForceRow { terms });
            }
        }
        for s in stroke_names {
            push(
                format!("{s}.stroke"),
                ChannelKind::Stroke,
                format!("stroke of absorber stage {s}"),
            );
        }
        Channels {
            channels,
            kinds,
            linear,
            forces,
            strokes,
        }
    }

    /// Number of channels.
    pub fn len(&self) -> usize {
        self.channels.len()
    }

    /// Whether there are no channels.
    pub fn is_empty(&self) -> bool {
        self.channels.is_empty()
    }

    /// The channel's name (e.g. `paw1.x.force`).
    pub fn name(&self, j: usize) -> &str {
        self.channels[j].name()
    }

    /// Units of channel `j` (`m`, `rad` or `N`).
    pub fn units(&self, j: usize) -> &str {
        &self.channels[j].units
    }

    /// Index of the channel named `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.channels.iter().position(|c| c.name() == name)
    }

    /// The channels as rows acting on `Q` at circular frequency ω (`m × n`), and their
    /// derivative with respect to a relative perturbation δ of ω in the inertia and damping
    /// terms and of `−δ F` in the memory (the step rule's model of the discrete scheme).
    pub fn complex_rows(
        &self,
        model: &Model,
        omega: f64,
    ) -> (DMatrix<Complex64>, DMatrix<Complex64>) {
        let n = model.dim();
        let m = self.len();
        let mut rows = DMatrix::<Complex64>::zeros(m, n);
        let mut drows = DMatrix::<Complex64>::zeros(m, n);
        let lin = self.linear.nrows();
        for r in 0..lin {
            for c in 0..n {
                rows[(r, c)] = Complex64::new(self.linear[(r, c)], 0.0);
            }
        }
        let w = Complex64::new(omega, 0.0);
        let fm: Vec<Complex64> = model
            .hereditary
            .iter()
            .map(|h| h.kernel.fourier(w))
            .collect();
        for (k, f) in self.forces.iter().enumerate() {
            for (b, c0, d, mat) in &f.terms {
                let fe = mat.map_or(Complex64::new(0.0, 0.0), |i| fm[i]);
                let coef = *c0 * (1.0 - fe) - Complex64::i() * omega * d;
                let dcoef = *c0 * fe - Complex64::i() * omega * d;
                for c in 0..n {
                    rows[(lin + k, c)] += coef * b[c];
                    drows[(lin + k, c)] += dcoef * b[c];
                }
            }
        }
        let off = lin + self.forces.len();
        for (k, b) in self.strokes.iter().enumerate() {
            for c in 0..n {
                rows[(off + k, c)] = Complex64::new(b[c], 0.0);
            }
        }
        (rows, drows)
    }

    /// Frequency-domain channel amplitudes at ω for coordinate amplitudes `q`.
    pub fn complex(&self, model: &Model, omega: f64, q: &DVector<Complex64>) -> DVector<Complex64> {
        self.complex_rows(model, omega).0 * q
    }

    /// A time-domain sampler for an integrator of the same model.
    pub fn sampler(&self, model: &Model, integ: &Integrator) -> Sampler {
        let derived = DerivedQuantities::new(model, integ);
        debug_assert_eq!(
            self.linear.nrows() + derived.len(),
            self.len(),
            "time-domain derived quantities match the channel list"
        );
        let n = model.dim();
        let observed = (n..self.linear.nrows())
            .map(|r| {
                (0..n)
                    .filter(|&c| self.linear[(r, c)] != 0.0)
                    .map(|c| (c, self.linear[(r, c)]))
                    .collect()
            })
            .collect();
        Sampler {
            observed,
            buf: vec![0.0; derived.len()],
            derived,
        }
    }

    /// The error denominators `max(|Y_jk|, 1e−3 A_kind)` of every channel j and order k
    /// (`y[k][j]`), and for kinds with no response the fallback scale (module docs).
    pub fn denominators(&self, y: &[DVector<Complex64>]) -> Vec<Vec<f64>> {
        let mut kind_max = [0.0f64; 7];
        let mut units_max = [0.0f64; 7];
        for yk in y {
            for j in 0..self.len() {
                let ki = self.kind_index(j);
                kind_max[ki] = kind_max[ki].max(yk[j].norm());
            }
        }
        for (ki, kind) in ChannelKind::ALL.iter().enumerate() {
            for (kj, other) in ChannelKind::ALL.iter().enumerate() {
                if kind.units() == other.units() {
                    units_max[ki] = units_max[ki].max(kind_max[kj]);
                }
            }
        }
        y.iter()
            .map(|yk| {
                (0..self.len())
                    .map(|j| {
                        let ki = self.kind_index(j);
                        if kind_max[ki] > 0.0 {
                            yk[j].norm().max(KIND_FLOOR * kind_max[ki])
                        } else {
                            // no response of this kind: agreement means round-off only
                            1e-9 * units_max[ki].max(f64::MIN_POSITIVE)
                        }
                    })
                    .collect()
            })
            .collect()
    }

    fn kind_index(&self, j: usize) -> usize {
        ChannelKind::ALL
            .iter()
            .position(|k| *k == self.kinds[j])
            .expect("every kind is listed")
    }
}

/// Samples the channels of a running integration (module docs).
#[derive(Debug)]
pub struct Sampler {
    /// Non-zeros of the observed points' rows.
    observed: Vec<Vec<(usize, f64)>>,
    derived: DerivedQuantities,
    buf: Vec<f64>,
}

impl Sampler {
    /// The channel values after a step of `integ` to `s`.
    pub fn sample(&mut self, integ: &Integrator, s: &State, out: &mut [f64]) {
        let n = s.q.len();
        out[..n].copy_from_slice(s.q.as_slice());
        let lin = n + self.observed.len();
        for (o, row) in out[n..lin].iter_mut().zip(&self.observed) {
            *o = row.iter().map(|&(c, x)| x * s.q[c]).sum();
        }
        self.derived.evaluate(integ, s, &mut self.buf);
        out[lin..].copy_from_slice(&self.buf);
    }
}
