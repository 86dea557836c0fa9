//! Quasi-static catenary mooring lines, linearized about the mean position into the body's
//! mooring stiffness on (surge, heave, pitch) (docs/CASE_FORMAT.md, `[[body.catenary]]`).
//!
//! Each line hangs in the vertical x–z plane between an anchor fixed to the earth and a fairlead
//! fixed to the hull. Its shape is the elastic catenary of a uniform line of submerged weight w
//! per metre and axial stiffness EA (EA = ∞: inextensible), in static equilibrium under its
//! weight and its end tensions. With H the horizontal tension (constant along the line) and V
//! the vertical tension at the fairlead, the fairlead lies, relative to the anchor, at
//! (the quasi-static line equations of Jonkman 2007, NREL/TP-500-41958, ch. 4, with the seabed
//! friction coefficient C_B = 0; the tests check the shape against z = a (cosh(x/a) − 1)):
//!
//! - fully suspended (V ≥ wL, or an anchor above the seabed), with V_A = V − wL, R = √(H² + V²),
//!   R_A = √(H² + V_A²):
//!   X = (H/w)(asinh(V/H) − asinh(V_A/H)) + H L/EA,
//!   Z = (R − R_A)/w + (V L − w L²/2)/EA;
//! - resting on the seabed from the anchor (anchor on the seabed, V < wL): the length
//!   L_B = L − V/w lies straight on the seabed (no friction: its tension is H), the rest is a
//!   catenary whose lowest point is the touchdown,
//!   X = L_B + (H/w) asinh(V/H) + H L/EA,   Z = (R − H)/w + V²/(2 w EA);
//! - slack (anchor on the seabed, X ≤ the span at H = 0): H = 0, the chain hangs vertically
//!   from the fairlead and the rest lies slack on the seabed.
//!
//! Both branches meet at V = wL (L_B = 0) with equal position and slope. Their Jacobian
//! J = ∂(X, Z)/∂(H, V) is symmetric (it is the Hessian of the line's complementary energy), so
//! the fairlead's stiffness −∂F/∂(x, z) = J⁻¹ (up to the sign of the horizontal direction) is
//! symmetric too.
//!
//! The solve, for a given fairlead position: the vertical tension V(H) from the Z equation
//! (increasing in V: a bracketed safeguarded Newton, [`crate::waves::safeguarded_newton`]),
//! then H from the X equation along V(H) (X increases with H), bracketed between H = 0 and a
//! doubling upper bound. A line that cannot reach (anchor–fairlead distance ≥ L for an
//! inextensible line) is an error.
//!
//! The body: the fairlead's rest position p in the body frame (reference point (0, 0) at the
//! still water level, PHYSICS.md §1) moves with (ξ1, ξ3, ξ5) to r = (ξ1, ξ3) + R(ξ5) p, R the
//! rotation right-handed about +y (x′ = x cos θ + z sin θ, z′ = −x sin θ + z cos θ). The lines'
//! generalized force is Q = Σ (F_x, F_z, a_z F_x − a_x F_z), a = R(ξ5) p, and its stiffness
//! K = −∂Q/∂q = Σ Gᵀ k G + diag(0, 0, F·a), G = [[1, 0, a_z], [0, 1, −a_x]] = ∂r/∂q, k the
//! fairlead's 2×2 stiffness; F·a is the geometric (moment-arm) term of the rotation
//! (∂²r/∂ξ5² = −a). The mean position solves Σ F_x = 0 for the surge offset; the heave and
//! pitch offsets are neglected (the hull's draft and trim as given are taken to include the
//! lines' mean pull, which is reported).

use nalgebra::Matrix3;

use crate::waves::safeguarded_newton;

/// Relative accuracy of the span and height a solved line reproduces (of the line length).
const POSITION_TOLERANCE: f64 = 1e-10;
/// Doublings allowed when a bracket is searched (2^1000 spans every finite f64).
const MAXIMUM_DOUBLINGS: usize = 1000;
/// How close to taut (relative to its reach) an inextensible line may be at the mean position.
const TAUT_MARGIN: f64 = 1e-9;
/// Relative residual of the lines' net horizontal force at the mean position (of Σ H).
const BALANCE_TOLERANCE: f64 = 1e-9;
/// Doublings of the surge search interval (2^200 line lengths is beyond any mooring).
const MAXIMUM_SURGE_DOUBLINGS: usize = 200;
/// Relative distance of an anchor to the seabed within which it lies on the seabed.
const SEABED_CONTACT_TOLERANCE: f64 = 1e-9;

/// One mooring line as the case gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct CatenaryLine {
    /// Unstretched length L, m.
    pub line_length_m: f64,
    /// Submerged weight per metre w (weight minus buoyancy), N/m.
    pub submerged_weight_n_per_m: f64,
    /// Axial stiffness EA, N; `None` for an inextensible line.
    pub axial_stiffness_n: Option<f64>,
    /// Fairlead (x, z) in the body frame at rest, m.
    pub fairlead_m: [f64; 2],
    /// Anchor (x, z), fixed, m (z ≥ −h).
    pub anchor_m: [f64; 2],
}

/// How a line lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regime {
    /// H = 0: the chain hangs vertically below the fairlead, the rest lies slack on the seabed.
    Slack,
    /// Part of the line rests on the seabed from the anchor to the touchdown point.
    Touchdown,
    /// The whole line hangs free of the seabed.
    Suspended,
}

impl Regime {
    /// The regime in words.
    pub fn name(self) -> &'static str {
        match self {
            Regime::Slack => "slack",
            Regime::Touchdown => "touchdown",
            Regime::Suspended => "fully suspended",
        }
    }
}

/// A line solved for one fairlead position.
#[derive(Debug, Clone, PartialEq)]
pub struct LineState {
    /// How the line lies.
    pub regime: Regime,
    /// Horizontal distance from the anchor to the fairlead X ≥ 0, m.
    pub span_m: f64,
    /// Height of the fairlead above the anchor Z, m.
    pub height_m: f64,
    /// Direction of the span: +1 when the fairlead lies at larger x than the anchor, else −1.
    pub direction: f64,
    /// Horizontal tension H (the same all along the line), N.
    pub horizontal_tension_n: f64,
    /// Vertical tension at the fairlead V, N.
    pub vertical_tension_n: f64,
    /// Tension at the fairlead √(H² + V²), N.
    pub fairlead_tension_n: f64,
    /// Unstretched length resting on the seabed, m (0 when fully suspended).
    pub touchdown_length_m: f64,
    /// The fairlead's stiffness −∂F/∂(x, z) (F the line's force on the body), rows and columns
    /// (x, z): N/m.
    pub fairlead_stiffness_n_per_m: [[f64; 2]; 2],
}

impl LineState {
    /// The line's force on the body at the fairlead (F_x, F_z), N: towards the anchor, down.
    pub fn force_n(&self) -> [f64; 2] {
        [-self.direction * self.horizontal_tension_n, -self.vertical_tension_n]
    }
}

/// Why a mooring cannot be solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MooringError {
    /// An inextensible line shorter than the distance it must span.
    #[error("line {line} cannot reach: its anchor lies {distance_m} m from the fairlead, no less than its length {length_m} m (an inextensible line would be taut with infinite tension; lengthen it, move the anchor closer, or give `axial_stiffness_n`)", distance_m = crate::error::Number::significant(*distance_m, 6), length_m = crate::error::Number(*length_m))]
    Unreachable {
        /// Index of the line in `body.catenary`.
        line: usize,
        /// Anchor–fairlead distance, m.
        distance_m: f64,
        /// Line length, m.
        length_m: f64,
    },
    /// A line anchored above the seabed would sag onto it.
    #[error("line {line} would sag to z = {lowest_z_m} m, below the seabed z = {seabed_z_m} m, while its anchor lies above the seabed: owc models seabed contact only for an anchor on the seabed (put the anchor at z = −h, or shorten the line)", lowest_z_m = crate::error::Number::significant(*lowest_z_m, 6), seabed_z_m = crate::error::Number(*seabed_z_m))]
    BelowSeabed {
        /// Index of the line.
        line: usize,
        /// Lowest point of the line, m.
        lowest_z_m: f64,
        /// The seabed, m.
        seabed_z_m: f64,
    },
    /// An anchor directly below its fairlead.
    #[error("line {line}: the anchor lies directly below the fairlead (same x): a vertical line gives no horizontal restoring and no direction; spread the anchor")]
    Vertical {
        /// Index of the line.
        line: usize,
    },
    /// Every anchor on the same side of its fairlead: nothing balances the horizontal pull.
    #[error("every anchor lies on the {side} side of its fairlead, so the lines' horizontal pull cannot balance at any surge offset: add a line anchored on the {opposite} side")]
    OneSided {
        /// `upwave (−x)` or `downwave (+x)`.
        side: &'static str,
        /// The other side.
        opposite: &'static str,
    },
    /// An inextensible line that would have to be taut to hold the others' pull.
    #[error("line {line} is inextensible and would have to be taut (infinite tension) to balance the other lines' horizontal pull: lengthen it, give it `axial_stiffness_n`, or ease the opposing lines")]
    TooShortToBalance {
        /// Index of the line.
        line: usize,
    },
    /// The inextensible lines' anchors are spread wider than their lengths allow together.
    #[error("the inextensible lines cannot all reach their anchors at any one surge offset: the anchors are spread wider than the lines' lengths allow (lengthen a line or move its anchor closer)")]
    NoCommonReach,
    /// A solve did not converge (a bracket not found, or the residual left too large).
    #[error("the catenary solve of line {line} did not converge ({what})")]
    NotConverged {
        /// Index of the line (or of the first line for the mean position).
        line: usize,
        /// What failed.
        what: String,
    },
}

/// The line's equations for a given H and V (private: the solver's view of one line).
#[derive(Debug, Clone, Copy)]
struct Profile {
    /// Index of the line, for errors.
    index: usize,
    /// L, m.
    length_m: f64,
    /// w, N/m.
    weight_n_per_m: f64,
    /// 1/EA, 1/N (0: inextensible).
    compliance_per_n: f64,
    /// Whether the anchor lies on the seabed (then the line may rest on it).
    seabed_contact: bool,
}

/// (X, Z) of the fairlead relative to the anchor and J = ∂(X, Z)/∂(H, V).
#[derive(Debug, Clone, Copy)]
struct Evaluation {
    span_m: f64,
    height_m: f64,
    /// [[∂X/∂H, ∂X/∂V], [∂Z/∂H, ∂Z/∂V]].
    jacobian: [[f64; 2]; 2],
}

/// H asinh(V/H), continuous to 0 at H = 0.
fn h_asinh(h: f64, v: f64) -> f64 {
    if h == 0.0 {
        0.0
    } else {
        h * (v / h).asinh()
    }
}

impl Profile {
    fn touches_down(&self, v: f64) -> bool {
        self.seabed_contact && v < self.weight_n_per_m * self.length_m
    }

    fn evaluate(&self, h: f64, v: f64) -> Evaluation {
        let (w, l, c) = (self.weight_n_per_m, self.length_m, self.compliance_per_n);
        let r = h.hypot(v);
        if self.touches_down(v) {
            let on_seabed = l - v / w;
            let x_h = if h == 0.0 {
                f64::INFINITY
            } else {
                ((v / h).asinh() - v / r) / w + c * l
            };
            let cross = if r == 0.0 { 0.0 } else { (h / r - 1.0) / w };
            let z_v = if r == 0.0 { 1.0 / w } else { v / r / w } + c * v / w;
            Evaluation {
                span_m: on_seabed + h_asinh(h, v) / w + c * h * l,
                height_m: (r - h) / w + c * v * v / (2.0 * w),
                jacobian: [[x_h, cross], [cross, z_v]],
            }
        } else {
            let va = v - w * l;
            let ra = h.hypot(va);
            let ratio = |t: f64, rt: f64| if rt == 0.0 { 0.0 } else { t / rt };
            let x_h = if h == 0.0 {
                f64::INFINITY
            } else {
                ((v / h).asinh() - (va / h).asinh() - v / r + va / ra) / w + c * l
            };
            let cross = (ratio(h, r) - ratio(h, ra)) / w;
            let z_v = (ratio(v, r) - ratio(va, ra)) / w + c * l;
            Evaluation {
                span_m: (h_asinh(h, v) - h_asinh(h, va)) / w + c * h * l,
                height_m: (r - ra) / w + c * (v * l - w * l * l / 2.0),
                jacobian: [[x_h, cross], [cross, z_v]],
            }
        }
    }

    /// V such that Z(H, V) = `height_m` (Z increases with V).
    fn vertical_tension(&self, h: f64, height_m: f64) -> Result<f64, MooringError> {
        let w_l = self.weight_n_per_m * self.length_m;
        let residual = |v: f64| self.evaluate(h, v).height_m - height_m;
        let failed = |what: &str| MooringError::NotConverged {
            line: self.index,
            what: format!("{what} (H = {} N)", crate::error::Number::significant(h, 6)),
        };
        // Z(H, 0) = 0 on the seabed branch; a suspended line may need V < 0 (a sag below the
        // anchor that rises to a fairlead lower than the anchor).
        let mut lower = if self.seabed_contact { 0.0 } else { -w_l };
        let mut doublings = 0;
        while residual(lower) > 0.0 {
            if self.seabed_contact || doublings == MAXIMUM_DOUBLINGS {
                return Err(failed("no lower bound of the vertical tension"));
            }
            lower *= 2.0;
            doublings += 1;
        }
        let mut upper = w_l;
        doublings = 0;
        while residual(upper) < 0.0 {
            if doublings == MAXIMUM_DOUBLINGS || !upper.is_finite() {
                return Err(failed("no upper bound of the vertical tension"));
            }
            upper *= 2.0;
            doublings += 1;
        }
        if residual(lower) == 0.0 {
            return Ok(lower);
        }
        let step = |v: f64| {
            let e = self.evaluate(h, v);
            (e.height_m - height_m, e.jacobian[1][1])
        };
        let start = 0.5 * (lower + upper);
        Ok(safeguarded_newton(step, lower, upper, start, 0.0))
    }

    /// H and V of the line whose fairlead lies at (X, Z) from the anchor, with its regime.
    fn solve(&self, span_m: f64, height_m: f64) -> Result<(f64, f64, Regime), MooringError> {
        let v_slack = self.vertical_tension(0.0, height_m)?;
        let slack_span = self.evaluate(0.0, v_slack).span_m;
        if span_m <= slack_span {
            return Ok((0.0, v_slack, Regime::Slack));
        }
        let span_residual = |h: f64| -> Result<(f64, f64), MooringError> {
            let v = self.vertical_tension(h, height_m)?;
            let e = self.evaluate(h, v);
            let [[x_h, x_v], [z_h, z_v]] = e.jacobian;
            // dX/dH along Z = const: the Schur complement of J.
            Ok((e.span_m - span_m, x_h - x_v * z_h / z_v))
        };
        let scale = self.weight_n_per_m * self.length_m;
        let mut upper = scale;
        let mut doublings = 0;
        while span_residual(upper)?.0 < 0.0 {
            if doublings == MAXIMUM_DOUBLINGS || !upper.is_finite() {
                return Err(MooringError::NotConverged {
                    line: self.index,
                    what: "no horizontal tension spans the distance".into(),
                });
            }
            upper *= 2.0;
            doublings += 1;
        }
        // The step closure cannot return errors: a failed inner solve gives NaN, which the
        // bracket logic treats as a bisection, and is caught by the residual check below.
        let step = |h: f64| span_residual(h).unwrap_or((f64::NAN, f64::NAN));
        let h = safeguarded_newton(step, 0.0, upper, 0.5 * upper, 0.0);
        let v = self.vertical_tension(h, height_m)?;
        let e = self.evaluate(h, v);
        let tolerance = POSITION_TOLERANCE * self.length_m.max(span_m.abs() + height_m.abs());
        if !((e.span_m - span_m).abs() <= tolerance && (e.height_m - height_m).abs() <= tolerance) {
            return Err(MooringError::NotConverged {
                line: self.index,
                what: format!(
                    "the solved line misses the fairlead by ({}, {}) m",
                    crate::error::Number::significant(e.span_m - span_m, 3),
                    crate::error::Number::significant(e.height_m - height_m, 3)
                ),
            });
        }
        let regime = if self.touches_down(v) {
            Regime::Touchdown
        } else {
            Regime::Suspended
        };
        Ok((h, v, regime))
    }

    /// The lowest point of a suspended line below its anchor (≤ 0), m.
    fn sag_below_anchor_m(&self, h: f64, v: f64) -> f64 {
        let va = v - self.weight_n_per_m * self.length_m;
        if va >= 0.0 {
            return 0.0;
        }
        (h - h.hypot(va)) / self.weight_n_per_m - self.compliance_per_n * va * va / (2.0 * self.weight_n_per_m)
    }
}

impl CatenaryLine {
    fn profile(&self, index: usize, seabed_z_m: f64) -> Profile {
        let depth_scale = seabed_z_m.abs().max(self.line_length_m);
        Profile {
            index,
            length_m: self.line_length_m,
            weight_n_per_m: self.submerged_weight_n_per_m,
            compliance_per_n: self.axial_stiffness_n.map_or(0.0, |ea| 1.0 / ea),
            seabed_contact: (self.anchor_m[1] - seabed_z_m).abs() <= SEABED_CONTACT_TOLERANCE * depth_scale,
        }
    }

    /// Solves line `index` for its fairlead at `fairlead_m` (x, z) in the earth frame, m, over
    /// a seabed at `seabed_z_m` (= −h).
    pub fn solve(&self, index: usize, fairlead_m: [f64; 2], seabed_z_m: f64) -> Result<LineState, MooringError> {
        let profile = self.profile(index, seabed_z_m);
        let offset = fairlead_m[0] - self.anchor_m[0];
        let span_m = offset.abs();
        let height_m = fairlead_m[1] - self.anchor_m[1];
        let distance_m = span_m.hypot(height_m);
        if self.axial_stiffness_n.is_none() && distance_m >= self.line_length_m {
            return Err(MooringError::Unreachable {
                line: index,
                distance_m,
                length_m: self.line_length_m,
            });
        }
        let (h, v, regime) = profile.solve(span_m, height_m)?;
        if !profile.seabed_contact {
            let lowest = self.anchor_m[1] + profile.sag_below_anchor_m(h, v);
            if lowest < seabed_z_m {
                return Err(MooringError::BelowSeabed {
                    line: index,
                    lowest_z_m: lowest,
                    seabed_z_m,
                });
            }
        }
        let direction = if offset < 0.0 { -1.0 } else { 1.0 };
        let w = self.submerged_weight_n_per_m;
        // ∂(H, V)/∂(X, Z) = J⁻¹; a slack line keeps H = 0 and lifts chain at dV/dZ = w/(1 + V/EA).
        let [[dh_dx, dh_dz], [dv_dx, dv_dz]] = if regime == Regime::Slack {
            [[0.0, 0.0], [0.0, w / (1.0 + profile.compliance_per_n * v)]]
        } else {
            let [[x_h, x_v], [z_h, z_v]] = profile.evaluate(h, v).jacobian;
            let det = x_h * z_v - x_v * z_h;
            [[z_v / det, -x_v / det], [-z_h / det, x_h / det]]
        };
        // F = (−e H, −V) with X = e (x − x_A): −∂F/∂(x, z) = [[H_X, e H_Z], [e V_X, V_Z]].
        let fairlead_stiffness_n_per_m = [[dh_dx, direction * dh_dz], [direction * dv_dx, dv_dz]];
        let touchdown_length_m = if regime == Regime::Suspended {
            0.0
        } else {
            self.line_length_m - v / w
        };
        Ok(LineState {
            regime,
            span_m,
            height_m,
            direction,
            horizontal_tension_n: h,
            vertical_tension_n: v,
            fairlead_tension_n: h.hypot(v),
            touchdown_length_m,
            fairlead_stiffness_n_per_m,
        })
    }

    /// Points (x, z) along the solved line in the earth frame, m, from the anchor to the
    /// fairlead: the touchdown point (if any), then `count` points of the hanging part equally
    /// spaced in unstretched arc length. A slack line's seabed part is not drawn.
    pub fn shape(&self, state: &LineState, count: usize) -> Vec<[f64; 2]> {
        let (w, l) = (self.submerged_weight_n_per_m, self.line_length_m);
        let c = self.axial_stiffness_n.map_or(0.0, |ea| 1.0 / ea);
        let (h, e) = (state.horizontal_tension_n, state.direction);
        let [x_a, z_a] = self.anchor_m;
        let mut points = vec![[x_a, z_a]];
        // The hanging part starts at the touchdown point (V = 0 there) or at the anchor.
        let (hanging_m, start_x_m, start_v_n) = match state.regime {
            Regime::Suspended => (l, 0.0, state.vertical_tension_n - w * l),
            Regime::Touchdown | Regime::Slack => {
                let on_seabed = state.touchdown_length_m;
                let x = if state.regime == Regime::Slack {
                    state.span_m
                } else {
                    on_seabed * (1.0 + c * h)
                };
                points.push([x_a + e * x, z_a]);
                (l - on_seabed, x, 0.0)
            }
        };
        let r0 = h.hypot(start_v_n);
        for k in 1..=count.max(1) {
            let s = hanging_m * k as f64 / count.max(1) as f64;
            let v = start_v_n + w * s;
            let x = (h_asinh(h, v) - h_asinh(h, start_v_n)) / w + c * h * s;
            let z = (h.hypot(v) - r0) / w + c * (start_v_n * s + w * s * s / 2.0);
            points.push([x_a + e * (start_x_m + x), z_a + z]);
        }
        points
    }
}

/// Where a body point at rest `p` (body frame, m) lies after (ξ1, ξ3, ξ5) (m, m, rad), and its
/// arm a = R(ξ5) p from the displaced reference point.
fn displaced(p: [f64; 2], q: [f64; 3]) -> ([f64; 2], [f64; 2]) {
    let (sin, cos) = q[2].sin_cos();
    let arm = [p[0] * cos + p[1] * sin, -p[0] * sin + p[1] * cos];
    ([q[0] + arm[0], q[1] + arm[1]], arm)
}

/// The lines solved with the body at (ξ1, ξ3, ξ5) = `q` (m, m, rad).
pub fn solve_lines(lines: &[CatenaryLine], seabed_z_m: f64, q: [f64; 3]) -> Result<Vec<LineState>, MooringError> {
    lines
        .iter()
        .enumerate()
        .map(|(k, line)| line.solve(k, displaced(line.fairlead_m, q).0, seabed_z_m))
        .collect()
}

/// The lines' generalized force on the body (F_x N, F_z N, M_y N·m about the displaced
/// reference point) with the body at `q` (m, m, rad).
pub fn generalized_force(lines: &[CatenaryLine], seabed_z_m: f64, q: [f64; 3]) -> Result<[f64; 3], MooringError> {
    let states = solve_lines(lines, seabed_z_m, q)?;
    let mut total = [0.0; 3];
    for (line, state) in lines.iter().zip(&states) {
        let (_, arm) = displaced(line.fairlead_m, q);
        let [fx, fz] = state.force_n();
        total[0] += fx;
        total[1] += fz;
        total[2] += arm[1] * fx - arm[0] * fz;
    }
    Ok(total)
}

/// The stiffness K = −∂Q/∂q of the lines on (surge, heave, pitch) at `q`, from their solved
/// states: Σ Gᵀ k G + diag(0, 0, F·a) (see the module documentation). SI: N/m, N/rad, N·m/m,
/// N·m/rad.
pub fn stiffness(lines: &[CatenaryLine], states: &[LineState], q: [f64; 3]) -> Matrix3<f64> {
    let mut total = Matrix3::zeros();
    for (line, state) in lines.iter().zip(states) {
        let (_, a) = displaced(line.fairlead_m, q);
        let g = nalgebra::Matrix2x3::new(1.0, 0.0, a[1], 0.0, 1.0, -a[0]);
        let [[k11, k12], [k21, k22]] = state.fairlead_stiffness_n_per_m;
        let k = nalgebra::Matrix2::new(k11, k12, k21, k22);
        let [fx, fz] = state.force_n();
        total += g.transpose() * k * g;
        total[(2, 2)] += fx * a[0] + fz * a[1];
    }
    total
}

/// The mooring at its mean position and its linearization there.
#[derive(Debug, Clone, PartialEq)]
pub struct MooringLinearization {
    /// Mean surge offset ξ1 where the lines' horizontal forces balance, m.
    pub mean_surge_offset_m: f64,
    /// Each line at the mean position.
    pub lines: Vec<LineState>,
    /// The lines' mean generalized force (F_x ≈ 0, F_z, M_y) at the mean position: N, N, N·m.
    /// Heave and pitch offsets are neglected: the hull's ballast is taken to carry F_z and M_y.
    pub mean_force: [f64; 3],
    /// K = −∂Q/∂q on (surge, heave, pitch) about the mean position, SI (symmetric).
    pub stiffness: Matrix3<f64>,
}

/// The lines of a case and their linearization.
#[derive(Debug, Clone, PartialEq)]
pub struct CatenaryMooring {
    /// The lines as checked.
    pub lines: Vec<CatenaryLine>,
    /// Their mean position and stiffness.
    pub linearization: MooringLinearization,
}

/// The mean position of the lines (the surge offset balancing their horizontal pull, heave and
/// pitch offsets neglected) and their stiffness there.
pub fn linearize(lines: &[CatenaryLine], seabed_z_m: f64) -> Result<MooringLinearization, MooringError> {
    for (k, line) in lines.iter().enumerate() {
        if line.anchor_m[0] == line.fairlead_m[0] {
            return Err(MooringError::Vertical { line: k });
        }
    }
    let pulls_left = lines.iter().any(|l| l.anchor_m[0] < l.fairlead_m[0]);
    let pulls_right = lines.iter().any(|l| l.anchor_m[0] > l.fairlead_m[0]);
    match (pulls_left, pulls_right) {
        (true, false) => {
            return Err(MooringError::OneSided {
                side: "upwave (−x)",
                opposite: "downwave (+x)",
            })
        }
        (false, true) => {
            return Err(MooringError::OneSided {
                side: "downwave (+x)",
                opposite: "upwave (−x)",
            })
        }
        _ => {}
    }
    // Every line must hang as given (reach its anchor, stay off the seabed) with the body at
    // rest: a failure is named by its line rather than found at some offset during the search.
    solve_lines(lines, seabed_z_m, [0.0; 3])?;
    let surge = |x: f64| generalized_force(lines, seabed_z_m, [x, 0.0, 0.0]).map(|f| f[0]);
    let (lower, upper) = surge_bracket(lines, &surge)?;
    let length_scale = lines.iter().map(|l| l.line_length_m).fold(0.0, f64::max);
    // Σ F_x decreases with ξ1; its slope is −K11.
    let step = |x: f64| -> (f64, f64) {
        let q = [x, 0.0, 0.0];
        match solve_lines(lines, seabed_z_m, q) {
            Ok(states) => {
                let force: f64 = states.iter().map(|s| s.force_n()[0]).sum();
                (force, -stiffness(lines, &states, q)[(0, 0)])
            }
            Err(_) => (f64::NAN, f64::NAN),
        }
    };
    let start = if lower < 0.0 && upper > 0.0 {
        0.0
    } else {
        0.5 * (lower + upper)
    };
    let mean = safeguarded_newton(step, lower, upper, start, 1e-14 * length_scale);
    let q = [mean, 0.0, 0.0];
    let states = solve_lines(lines, seabed_z_m, q)?;
    let stiffness = stiffness(lines, &states, q);
    let mean_force = generalized_force(lines, seabed_z_m, q)?;
    let pull: f64 = states.iter().map(|s| s.horizontal_tension_n).sum();
    let balanced = mean_force[0].abs() <= BALANCE_TOLERANCE * pull;
    if !balanced {
        return Err(MooringError::NotConverged {
            line: 0,
            what: format!(
                "the lines' net horizontal force at the mean position is {} N of a total pull {} N",
                crate::error::Number::significant(mean_force[0], 3),
                crate::error::Number::significant(pull, 6)
            ),
        });
    }
    Ok(MooringLinearization {
        mean_surge_offset_m: mean,
        lines: states,
        mean_force,
        stiffness,
    })
}

/// Surge offsets (lower, upper), m, with Σ F_x > 0 at lower and < 0 at upper. Inextensible
/// lines bound the offsets to where each one reaches its anchor; a bound comes in from the taut
/// limit by a small fraction of the reach, where that line's pull dominates.
fn surge_bracket(
    lines: &[CatenaryLine],
    surge: &dyn Fn(f64) -> Result<f64, MooringError>,
) -> Result<(f64, f64), MooringError> {
    // The inextensible lines' reach: (offset limit, line) at each side, 1e-9 of the reach short
    // of taut. A line that cannot hold the others' pull there would be taut to within rounding
    // at the balance, its stiffness beyond anything a linearization can use: it is refused.
    let margin = TAUT_MARGIN;
    let (mut low, mut high) = ((f64::NEG_INFINITY, None), (f64::INFINITY, None));
    for (k, line) in lines.iter().enumerate() {
        if line.axial_stiffness_n.is_some() {
            continue;
        }
        let height = line.fairlead_m[1] - line.anchor_m[1];
        let l = line.line_length_m;
        if height.abs() >= l {
            return Err(MooringError::Unreachable {
                line: k,
                distance_m: height.abs(),
                length_m: l,
            });
        }
        let reach = (l * l - height * height).sqrt();
        let centre = line.anchor_m[0] - line.fairlead_m[0];
        if centre - reach * (1.0 - margin) > low.0 {
            low = (centre - reach * (1.0 - margin), Some(k));
        }
        if centre + reach * (1.0 - margin) < high.0 {
            high = (centre + reach * (1.0 - margin), Some(k));
        }
    }
    if low.0 >= high.0 {
        return Err(MooringError::NoCommonReach);
    }
    let mut scale = lines
        .iter()
        .map(|l| (l.anchor_m[0] - l.fairlead_m[0]).abs() + l.line_length_m)
        .fold(0.0, f64::max);
    for _ in 0..MAXIMUM_SURGE_DOUBLINGS {
        let lower = low.0.max(-scale);
        let upper = high.0.min(scale);
        let (f_lower, f_upper) = (surge(lower)?, surge(upper)?);
        if f_lower > 0.0 && f_upper < 0.0 {
            return Ok((lower, upper));
        }
        // A side bounded by a taut inextensible line that still cannot hold the others.
        let binding = if f_lower <= 0.0 && lower == low.0 {
            low.1
        } else if f_upper >= 0.0 && upper == high.0 {
            high.1
        } else {
            None
        };
        if let Some(line) = binding {
            return Err(MooringError::TooShortToBalance { line });
        }
        scale *= 2.0;
    }
    Err(MooringError::NotConverged {
        line: 0,
        what: "no surge offset balances the lines' horizontal pull".into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEPTH: f64 = 0.75;

    /// A chain like Table 1's (1.23 m) from a fairlead at the keel to an anchor on the seabed.
    fn chain(anchor_x: f64, axial_stiffness_n: Option<f64>) -> CatenaryLine {
        CatenaryLine {
            line_length_m: 1.23,
            submerged_weight_n_per_m: 1.5,
            axial_stiffness_n,
            fairlead_m: [0.0, -0.1],
            anchor_m: [anchor_x, -DEPTH],
        }
    }

    /// Faltinsen (1990), Sea Loads on Ships and Offshore Structures, ch. 8: the horizontal
    /// stiffness of an inextensible line with touchdown, k_x = w / (−2 (1 + 2a/h)^{−1/2} +
    /// arccosh(1 + h/a)), a = H/w. Derived again here: with s = √(h² + 2ah) the hanging length,
    /// X = L − s + a asinh(s/a), and dX/da = −2h/s + asinh(s/a) = −2(1 + 2a/h)^{−1/2} +
    /// arccosh(1 + h/a) (using a² + s² = (a + h)²); k_x = dH/dX = w / (dX/da).
    fn faltinsen_horizontal_stiffness(w: f64, h_tension: f64, height: f64) -> f64 {
        let a = h_tension / w;
        w / (-2.0 / (1.0 + 2.0 * a / height).sqrt() + (1.0 + height / a).acosh())
    }

    #[test]
    fn horizontal_stiffness_with_touchdown_matches_the_closed_form() {
        for anchor_x in [-0.7, -0.8, -0.85, -0.9, -0.95] {
            let line = chain(anchor_x, None);
            let state = line.solve(0, line.fairlead_m, -DEPTH).expect("solve");
            assert_eq!(state.regime, Regime::Touchdown, "anchor at {anchor_x}");
            let expected = faltinsen_horizontal_stiffness(1.5, state.horizontal_tension_n, state.height_m);
            let k = state.fairlead_stiffness_n_per_m[0][0];
            assert!(((k - expected) / expected).abs() < 1e-9, "{k} vs {expected}");
        }
    }

    #[test]
    fn the_shape_is_the_catenary_and_the_fairlead_tension_is_h_plus_w_h() {
        let line = chain(-0.9, None);
        let state = line.solve(0, line.fairlead_m, -DEPTH).expect("solve");
        assert_eq!(state.regime, Regime::Touchdown);
        let a = state.horizontal_tension_n / 1.5;
        let points = line.shape(&state, 50);
        let touchdown = points[1];
        assert!((touchdown[1] + DEPTH).abs() < 1e-15);
        assert!(((touchdown[0] - (-0.9)) - state.touchdown_length_m).abs() < 1e-12);
        let mut length = (touchdown[0] - points[0][0]).abs();
        for pair in points[1..].windows(2) {
            length += ((pair[1][0] - pair[0][0]).powi(2) + (pair[1][1] - pair[0][1]).powi(2)).sqrt();
        }
        for p in &points[1..] {
            let z = -DEPTH + a * (((p[0] - touchdown[0]) / a).cosh() - 1.0);
            assert!((p[1] - z).abs() < 1e-12, "{p:?}: catenary gives z = {z}");
        }
        let end = points[points.len() - 1];
        assert!((end[0] - 0.0).abs() < 1e-10 && (end[1] + 0.1).abs() < 1e-10, "{end:?}");
        // The polyline's length approaches L from below (chords of a convex curve, 50 of them).
        assert!(length < 1.23 && length > 1.23 * (1.0 - 1e-4), "{length}");
        let expected = state.horizontal_tension_n + 1.5 * state.height_m;
        assert!((state.fairlead_tension_n - expected).abs() < 1e-12 * expected);
    }

    #[test]
    fn a_suspended_line_satisfies_the_catenary_through_both_ends() {
        // Anchor above the seabed, short span: fully suspended.
        let line = CatenaryLine {
            line_length_m: 1.0,
            submerged_weight_n_per_m: 2.0,
            axial_stiffness_n: None,
            fairlead_m: [0.0, -0.1],
            anchor_m: [-0.8, -0.5],
        };
        let state = line.solve(0, line.fairlead_m, -DEPTH).expect("solve");
        assert_eq!(state.regime, Regime::Suspended);
        let a = state.horizontal_tension_n / 2.0;
        // The vertex abscissa x0: z − z0 = a (cosh((x − x0)/a) − 1) through every point.
        let points = line.shape(&state, 40);
        let va = state.vertical_tension_n - 2.0;
        let x0 = -0.8 - a * (va / state.horizontal_tension_n).asinh();
        let z0 = -0.5 - a * ((((-0.8) - x0) / a).cosh() - 1.0);
        for p in &points {
            let z = z0 + a * (((p[0] - x0) / a).cosh() - 1.0);
            assert!((p[1] - z).abs() < 1e-12, "{p:?} vs {z}");
        }
        assert!((points[40][0]).abs() < 1e-10 && (points[40][1] + 0.1).abs() < 1e-10);
    }

    #[test]
    fn an_elastic_line_tends_to_the_inextensible_one() {
        let rigid = chain(-1.0, None).solve(0, [0.0, -0.1], -DEPTH).expect("solve");
        let mut previous = f64::INFINITY;
        for ea in [1e3, 1e4, 1e5, 1e6, 1e7] {
            let elastic = chain(-1.0, Some(ea)).solve(0, [0.0, -0.1], -DEPTH).expect("solve");
            let error =
                ((elastic.horizontal_tension_n - rigid.horizontal_tension_n) / rigid.horizontal_tension_n).abs();
            // The stretch is O(T/EA): the error falls tenfold per decade of EA.
            assert!(
                error < previous / 5.0 || error < 1e-9,
                "EA = {ea}: {error} after {previous}"
            );
            previous = error;
        }
        assert!(previous < 1e-4, "{previous}");
    }

    /// Central differences of the generalized force. The step balances truncation, δ²/6 times
    /// the third derivative of Q (measured: 2e-6 of K at δ = 1e-4, falling as δ²), against
    /// rounding, about 1e-15 |Q| / δ (the lines are solved to 1e-15 relative: 1e-10 of K at
    /// δ = 1e-5): δ = 1e-5 m (rad) leaves ≈ 2e-8 of K, within the 1e-7 asserted.
    fn finite_difference_stiffness(lines: &[CatenaryLine], q: [f64; 3], step: f64) -> Matrix3<f64> {
        let mut k = Matrix3::zeros();
        for j in 0..3 {
            let (mut plus, mut minus) = (q, q);
            plus[j] += step;
            minus[j] -= step;
            let fp = generalized_force(lines, -DEPTH, plus).expect("plus");
            let fm = generalized_force(lines, -DEPTH, minus).expect("minus");
            for i in 0..3 {
                k[(i, j)] = -(fp[i] - fm[i]) / (2.0 * step);
            }
        }
        k
    }

    #[test]
    fn the_stiffness_matches_central_differences_of_the_force() {
        for ea in [None, Some(2e3)] {
            let lines = vec![
                CatenaryLine {
                    fairlead_m: [-0.2, -0.12],
                    ..chain(-1.1, ea)
                },
                CatenaryLine {
                    fairlead_m: [0.25, -0.08],
                    line_length_m: 1.1,
                    ..chain(1.0, ea)
                },
            ];
            let mooring = linearize(&lines, -DEPTH).expect("linearize");
            let q = [mooring.mean_surge_offset_m, 0.0, 0.0];
            assert!(mooring.mean_force[0].abs() < 1e-9, "{:?}", mooring.mean_force);
            let fd = finite_difference_stiffness(&lines, q, 1e-5);
            let k = mooring.stiffness;
            let scale = k.abs().max();
            for i in 0..3 {
                for j in 0..3 {
                    assert!(
                        (k[(i, j)] - fd[(i, j)]).abs() < 1e-7 * scale,
                        "EA {ea:?} K[{i}][{j}] = {} vs {}",
                        k[(i, j)],
                        fd[(i, j)]
                    );
                }
            }
            assert!((k - k.transpose()).abs().max() <= 1e-12 * scale);
        }
    }

    #[test]
    fn the_stiffness_matches_central_differences_away_from_equilibrium_in_every_regime() {
        // K = −∂Q/∂q holds at any position, not only at the mean; a heaved and pitched body with
        // one line suspended (anchor on the seabed), one with touchdown, one elastic.
        let lines = vec![
            chain(-1.0, None),
            chain(0.9, None),
            CatenaryLine {
                fairlead_m: [0.3, -0.05],
                ..chain(1.05, Some(5e2))
            },
        ];
        let q = [0.01, -0.02, 0.05];
        let states = solve_lines(&lines, -DEPTH, q).expect("solve");
        let regimes: Vec<Regime> = states.iter().map(|s| s.regime).collect();
        assert!(
            regimes.contains(&Regime::Suspended) && regimes.contains(&Regime::Touchdown),
            "{regimes:?}"
        );
        let k = stiffness(&lines, &states, q);
        let fd = finite_difference_stiffness(&lines, q, 1e-5);
        let scale = k.abs().max();
        assert!((k - fd).abs().max() < 1e-7 * scale, "{k} vs {fd}");
    }

    #[test]
    fn two_symmetric_lines_have_no_offset_and_twice_one_lines_surge_stiffness() {
        let left = chain(-0.9, None);
        let right = chain(0.9, None);
        let mooring = linearize(&[left.clone(), right], -DEPTH).expect("linearize");
        assert!(
            mooring.mean_surge_offset_m.abs() < 1e-12,
            "{}",
            mooring.mean_surge_offset_m
        );
        let single = left.solve(0, left.fairlead_m, -DEPTH).expect("solve");
        let k_x = faltinsen_horizontal_stiffness(1.5, single.horizontal_tension_n, single.height_m);
        assert!((mooring.stiffness[(0, 0)] - 2.0 * k_x).abs() < 1e-9 * k_x);
        // Symmetry about x = 0: no surge–heave coupling.
        assert!(mooring.stiffness[(0, 1)].abs() < 1e-9 * k_x);
    }

    #[test]
    fn bad_moorings_are_refused_with_the_line_named() {
        let short = CatenaryLine {
            line_length_m: 0.5,
            ..chain(-1.0, None)
        };
        let error = short.solve(3, short.fairlead_m, -DEPTH).expect_err("too short");
        assert!(matches!(error, MooringError::Unreachable { line: 3, .. }), "{error}");
        assert!(error.to_string().contains("line 3 cannot reach"), "{error}");
        let error = linearize(&[chain(-1.0, None), chain(-0.9, None)], -DEPTH).expect_err("one-sided");
        assert!(
            error
                .to_string()
                .contains("add a line anchored on the downwave (+x) side"),
            "{error}"
        );
        // An elastic line stretched to twice its length pulls harder than the inextensible one
        // opposite can hold short of taut.
        let stretched = CatenaryLine {
            line_length_m: 0.5,
            ..chain(0.9, Some(5e4))
        };
        let error = linearize(&[chain(-0.9, None), stretched], -DEPTH).expect_err("cannot balance");
        assert!(matches!(error, MooringError::TooShortToBalance { line: 0 }), "{error}");
        let sagging = CatenaryLine {
            line_length_m: 2.0,
            anchor_m: [-0.8, -0.5],
            ..chain(-0.8, None)
        };
        let error = sagging.solve(1, sagging.fairlead_m, -DEPTH).expect_err("sags");
        assert!(matches!(error, MooringError::BelowSeabed { line: 1, .. }), "{error}");
    }

    #[test]
    fn a_slack_line_pulls_only_its_hanging_weight() {
        // Span below L − h: slack, H = 0, V = w h.
        let line = chain(-0.3, None);
        let state = line.solve(0, line.fairlead_m, -DEPTH).expect("solve");
        assert_eq!(state.regime, Regime::Slack);
        assert_eq!(state.horizontal_tension_n, 0.0);
        assert!((state.vertical_tension_n - 1.5 * 0.65).abs() < 1e-12);
        assert!((state.fairlead_stiffness_n_per_m[1][1] - 1.5).abs() < 1e-12);
    }
}
