//! An independent time-domain reference for machines whose kernels are all exponential
//! (`α = 1`, `R = A e^{−βt}`): the memory integral `∫₀ᵗ R(t−τ) q(τ) dτ = A z` with
//! `z' = q − β z`, `z(0) = 0`, turns the hereditary equations of motion into the ODE
//! `M q'' + C q' + K q − Σ_m A_m K_m z_m = f(t)`, integrated by classical 4th-order
//! Runge–Kutta. The matrices and the load are built here from the case TOML and SPEC §1
//! (kinematics `B(r) = [I, −[r]×]`, supports, one-stage absorbers on a coordinate axis with
//! `tuned_hz`, carried absorber mass, harmonic forces of order 1 at constant speed) — not from
//! rheodyn's `Model`, its load routine or its rotor.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

const AXES: [&str; 3] = ["x", "y", "z"];

fn num(v: &toml::Value) -> f64 {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .expect("a number")
}

fn vec3(v: &toml::Value) -> Vector3<f64> {
    let a = v.as_array().expect("an array of 3");
    Vector3::new(num(&a[0]), num(&a[1]), num(&a[2]))
}

fn axis(v: &toml::Value) -> Vector3<f64> {
    let i = AXES
        .iter()
        .position(|a| Some(*a) == v.as_str())
        .expect("a coordinate axis");
    Vector3::ith(i, 1.0)
}

/// `B(r) = [I₃, −[r]×]` (3 × 6).
fn bmap(r: &Vector3<f64>) -> DMatrix<f64> {
    let mut b = DMatrix::zeros(3, 6);
    for i in 0..3 {
        b[(i, i)] = 1.0;
    }
    let neg_skew = Matrix3::new(0.0, r.z, -r.y, -r.z, 0.0, r.x, r.y, -r.x, 0.0);
    b.view_mut((0, 3), (3, 3)).copy_from(&neg_skew);
    b
}

/// The ODE of an exponential-kernel machine.
#[derive(Debug)]
pub struct OdeMachine {
    n: usize,
    minv: DMatrix<f64>,
    c: DMatrix<f64>,
    k: DMatrix<f64>,
    /// `(A, β, K_m)` per hereditary material.
    memory: Vec<(f64, f64, DMatrix<f64>)>,
    /// Load vectors with their phase: `f(t) = Σ g sin(2π f_rot t + ν)`.
    loads: Vec<(DVector<f64>, f64)>,
    speed_hz: f64,
}

impl OdeMachine {
    /// From the case text (TOML), at constant rotor speed `speed_hz`.
    pub fn from_case(text: &str, speed_hz: f64) -> OdeMachine {
        let case: toml::Table = text.parse().expect("TOML");
        let body = case["body"].as_table().expect("[body]");
        assert!(body.get("centre_of_mass").is_none() && body.get("dofs").is_none());
        let absorbers = case
            .get("absorber")
            .and_then(|a| a.as_array())
            .cloned()
            .unwrap_or_default();
        let n = 6 + absorbers.len();
        let mut m = DMatrix::zeros(n, n);
        let m0 = num(&body["mass"]);
        let j = vec3(&body["inertia"]);
        for i in 0..3 {
            m[(i, i)] = m0;
            m[(3 + i, 3 + i)] = j[i];
        }
        let materials = case["materials"].as_table().expect("[materials]");
        let kernel = |name: Option<&toml::Value>| {
            name.map(|v| {
                let t = materials[v.as_str().expect("material name")]
                    .as_table()
                    .expect("material");
                assert_eq!(num(&t["alpha"]), 1.0, "exponential kernels only");
                (
                    v.as_str().unwrap().to_owned(),
                    num(&t["A"]),
                    num(&t["beta"]),
                )
            })
        };
        let mut k = DMatrix::zeros(n, n);
        let mut c = DMatrix::zeros(n, n);
        let mut memory: Vec<(String, f64, f64, DMatrix<f64>)> = Vec::new();
        let mut add = |b: &DVector<f64>, c0: f64, d: f64, mat: Option<(String, f64, f64)>| {
            let bb = b * b.transpose();
            k += &bb * c0;
            c += &bb * d;
            if let Some((name, a, beta)) = mat {
                match memory.iter_mut().find(|e| e.0 == name) {
                    Some(e) => e.3 += &bb * c0,
                    None => memory.push((name, a, beta, &bb * c0)),
                }
            }
        };
        for s in case["support"].as_array().expect("[[support]]") {
            let s = s.as_table().expect("support");
            let bm = bmap(&vec3(&s["at"]));
            let stiff = vec3(&s["stiffness"]);
            let damp = s.get("damping").map_or(Vector3::zeros(), vec3);
            for a in 0..3 {
                if stiff[a] > 0.0 || damp[a] > 0.0 {
                    let mut b = DVector::zeros(n);
                    b.rows_mut(0, 6).copy_from(&bm.row(a).transpose());
                    add(&b, stiff[a], damp[a], kernel(s.get("material")));
                }
            }
        }
        for (i, ab) in absorbers.iter().enumerate() {
            let ab = ab.as_table().expect("absorber");
            let bm = bmap(&vec3(&ab["at"]));
            let nv = axis(&ab["axis"]);
            let mass = ab["mass"].as_array().expect("mass");
            assert_eq!(mass.len(), 1, "one-stage absorbers only");
            let ma = num(&mass[0]);
            let idx = 6 + i;
            m[(idx, idx)] = ma;
            let carried = bm.transpose() * (Matrix3::identity() - nv * nv.transpose()) * &bm;
            let mut body_block = m.view_mut((0, 0), (6, 6));
            body_block += carried * ma;
            let mat = kernel(ab.get("material"));
            // tuning rule m ω_t² = c0 Re[1 − F(ω_t)], F = A/(β − iω) for α = 1
            let wt =
                2.0 * std::f64::consts::PI * num(&ab["tuned_hz"].as_array().expect("tuned_hz")[0]);
            let re = mat
                .as_ref()
                .map_or(1.0, |(_, a, beta)| 1.0 - a * beta / (beta * beta + wt * wt));
            let c0 = ma * wt * wt / re;
            let d = ab
                .get("damping")
                .map_or(0.0, |v| num(&v.as_array().expect("damping")[0]));
            let mut b = DVector::zeros(n);
            b.rows_mut(0, 6)
                .copy_from(&(nv.transpose() * &bm).transpose());
            b[idx] = -1.0;
            add(&b, c0, d, mat);
        }
        let mut loads = Vec::new();
        for f in case["force"].as_array().expect("[[force]]") {
            let f = f.as_table().expect("force");
            assert_eq!(f["kind"].as_str(), Some("harmonic"));
            assert!(f.get("order").is_none_or(|o| num(o) == 1.0));
            let force = axis(&f["direction"]) * num(&f["amplitude"]);
            let mut g = DVector::zeros(n);
            g.rows_mut(0, 6)
                .copy_from(&(bmap(&vec3(&f["at"])).transpose() * force));
            let nu = f.get("phase_deg").map_or(0.0, num).to_radians();
            loads.push((g, nu));
        }
        OdeMachine {
            n,
            minv: m.try_inverse().expect("M is invertible"),
            c,
            k,
            memory: memory.into_iter().map(|(_, a, b, km)| (a, b, km)).collect(),
            loads,
            speed_hz,
        }
    }

    /// Number of coordinates (body, then absorber masses in case order).
    pub fn dim(&self) -> usize {
        self.n
    }

    fn deriv(&self, t: f64, y: &DVector<f64>) -> DVector<f64> {
        let n = self.n;
        let q = y.rows(0, n);
        let v = y.rows(n, n);
        let phase = 2.0 * std::f64::consts::PI * self.speed_hz * t;
        let mut force = -(&self.c * v) - &self.k * q;
        for (g, nu) in &self.loads {
            force += g * (phase + nu).sin();
        }
        for (m, (a, _, km)) in self.memory.iter().enumerate() {
            force += km * y.rows(2 * n + m * n, n) * *a;
        }
        let mut d = DVector::zeros(y.len());
        d.rows_mut(0, n).copy_from(&v);
        d.rows_mut(n, n).copy_from(&(&self.minv * force));
        for (m, (_, beta, _)) in self.memory.iter().enumerate() {
            let z = y.rows(2 * n + m * n, n);
            d.rows_mut(2 * n + m * n, n).copy_from(&(q - z * *beta));
        }
        d
    }

    /// The coordinates at `t = k dt`, `k = 0..=steps`, from rest.
    pub fn rk4(&self, dt: f64, steps: usize) -> Vec<Vec<f64>> {
        let n = self.n;
        let mut y = DVector::zeros(2 * n + self.memory.len() * n);
        let mut out = vec![y.rows(0, n).iter().copied().collect()];
        for k in 0..steps {
            let t = k as f64 * dt;
            let k1 = self.deriv(t, &y);
            let k2 = self.deriv(t + dt / 2.0, &(&y + &k1 * (dt / 2.0)));
            let k3 = self.deriv(t + dt / 2.0, &(&y + &k2 * (dt / 2.0)));
            let k4 = self.deriv(t + dt, &(&y + &k3 * dt));
            y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
            out.push(y.rows(0, n).iter().copied().collect());
        }
        out
    }
}
