//! A turbine rotor's generator control law (docs/PTO.md "Rotor and control"): the rotor's data
//! and the generator's torque T_gen(Ω) = T_c + T_b, with T_c = min(a Ω^b, P_cap/Ω) and the brake
//! T_b above Ω_max. A leaf: the turbine holds a [`Rotor`], and `rotor.rs` integrates it with the
//! turbine's torque.

/// Relative overspeed over which the brake above Ω_max reaches the control's torque at Ω_max.
pub const BRAKE_OVERSPEED: f64 = 0.01;

/// A rotor of inertia I with the generator's power-law control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotor {
    /// Polar moment of inertia I of the rotor and generator, kg m².
    pub inertia_kg_m2: f64,
    /// a of T_c = a Ω^b, N m (s/rad)^b.
    pub coefficient_n_m_s_b: f64,
    /// b of T_c = a Ω^b, dimensionless.
    pub exponent: f64,
    /// Ω_max, above which the brake acts, rad/s (∞: none).
    pub maximum_speed_rad_s: f64,
}

/// The generator's torques at a speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorTorque {
    /// T_gen = T_c + T_b, N m.
    pub total_n_m: f64,
    /// dT_gen/dΩ, N m s.
    pub slope_n_m_s: f64,
    /// The control's T_c (converted to electricity), N m.
    pub control_n_m: f64,
    /// dT_c/dΩ, N m s.
    pub control_slope_n_m_s: f64,
}

impl Rotor {
    /// T_c = min(a Ω^b, P_cap/Ω) and its slope at Ω > 0 (rad/s), P_cap in W.
    #[inline]
    fn control(&self, speed: f64, cap_w: f64) -> (f64, f64) {
        // b = 2 (the usual law) by a product: powf costs as much as the rest of the step's
        // rotor update.
        let power = if self.exponent == 2.0 {
            speed * speed
        } else {
            speed.powf(self.exponent)
        };
        let law = self.coefficient_n_m_s_b * power;
        if law * speed > cap_w {
            (cap_w / speed, -cap_w / (speed * speed))
        } else {
            (law, self.exponent * law / speed)
        }
    }

    /// The generator's torque at Ω (rad/s) with the mechanical cap P_cap (W).
    #[inline]
    pub fn generator_torque(&self, speed_rad_s: f64, cap_w: f64) -> GeneratorTorque {
        let (control, slope) = self.control(speed_rad_s, cap_w);
        let over = speed_rad_s - self.maximum_speed_rad_s;
        if over > 0.0 {
            let limit = self.maximum_speed_rad_s;
            let stiffness = self.control(limit, cap_w).0 / (BRAKE_OVERSPEED * limit);
            GeneratorTorque {
                total_n_m: control + stiffness * over,
                slope_n_m_s: slope + stiffness,
                control_n_m: control,
                control_slope_n_m_s: slope,
            }
        } else {
            GeneratorTorque {
                total_n_m: control,
                slope_n_m_s: slope,
                control_n_m: control,
                control_slope_n_m_s: slope,
            }
        }
    }
}
