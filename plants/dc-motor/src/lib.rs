//! A permanent-magnet DC motor drive (Isermann's 550 W, 2500 rpm benchmark motor).
//!
//! States: armature current I [A] and speed ω [rad/s]; inputs: armature voltage U [V]
//! and load torque M_L [N·m], the load optionally shaped in time by a [`LoadProfile`].
//! Faults are magnitudes in [0, 1]: winding-resistance rise, Coulomb and viscous bearing
//! friction rise, flux loss (demagnetisation), offset and gain errors of the current and
//! speed sensors, and an extra load torque of fixed sign: an active load such as a hanging
//! weight, which pulls the same way whichever way the shaft turns (not friction, which
//! opposes the motion). Plain Rust, no FMI: the FMU and the built-in plant both step this.

pub mod diagnosis;
mod profile;

pub use profile::{LoadProfile, ProfileError};

use gdmi_ode::integrate;

/// The motor's constants (Isermann's values by default), SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// Armature resistance [Ω].
    pub r: f64,
    /// Armature inductance [H].
    pub l: f64,
    /// Flux linkage Ψ [V·s].
    pub psi: f64,
    /// Brush-voltage coefficient K_B [V·s/A].
    pub k_b: f64,
    /// Inertia of rotor and load [kg·m²].
    pub j: f64,
    /// Viscous friction M_F1 [N·m·s].
    pub m_f1: f64,
    /// Coulomb friction M_F0 [N·m].
    pub m_f0: f64,
    /// Below this speed [rad/s] Coulomb friction grows linearly instead of jumping.
    pub coulomb_linear_below: f64,
    /// Fault magnitude 1 means: R rises by this fraction...
    pub r_rise_max: f64,
    /// ...each friction coefficient rises by this fraction...
    pub friction_rise_max: f64,
    /// ...Ψ drops by this fraction...
    pub flux_loss_max: f64,
    /// ...the current sensor is off by this many amperes, the speed sensor by this many
    /// rad/s, and either sensor's gain is off by this fraction.
    pub current_offset_max: f64,
    pub speed_offset_max: f64,
    pub gain_error_max: f64,
    /// ...and an extra load torque of this many N·m acts on the shaft.
    pub load_fault_max: f64,
    /// The integrator's fixed step [s] (the electrical time constant is ~4.5 ms).
    pub step: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            r: 1.52,
            l: 6.82e-3,
            psi: 0.33,
            k_b: 2.21e-3,
            j: 1.92e-3,
            m_f1: 0.36e-3,
            m_f0: 0.11,
            coulomb_linear_below: 0.01,
            r_rise_max: 1.0,
            friction_rise_max: 2.0,
            flux_loss_max: 0.5,
            current_offset_max: 0.5,
            speed_offset_max: 5.0,
            gain_error_max: 0.1,
            load_fault_max: 0.5,
            step: 1e-4,
        }
    }
}

/// Fault magnitudes, each in [0, 1]; all zero is the healthy motor.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Faults {
    /// Winding-resistance rise: R·(1 + f·r_rise_max).
    pub resistance: f64,
    /// Bearing friction rise, Coulomb and viscous: M_F·(1 + f·friction_rise_max).
    pub coulomb: f64,
    pub viscous: f64,
    /// Demagnetisation: Ψ·(1 − f·flux_loss_max).
    pub flux_loss: f64,
    /// Current and speed sensor offsets and gain errors.
    pub current_offset: f64,
    pub current_gain: f64,
    pub speed_offset: f64,
    pub speed_gain: f64,
    /// Extra load torque: f·load_fault_max, whichever way the motor turns.
    pub load: f64,
}

/// The physical coefficients after the faults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Effective {
    pub r: f64,
    pub psi: f64,
    pub m_f0: f64,
    pub m_f1: f64,
    /// The extra load torque of the load fault [N·m].
    pub m_extra: f64,
}

impl Effective {
    pub fn of(p: &Params, f: &Faults) -> Self {
        Effective {
            r: p.r * (1.0 + f.resistance * p.r_rise_max),
            psi: p.psi * (1.0 - f.flux_loss * p.flux_loss_max),
            m_f0: p.m_f0 * (1.0 + f.coulomb * p.friction_rise_max),
            m_f1: p.m_f1 * (1.0 + f.viscous * p.friction_rise_max),
            m_extra: f.load * p.load_fault_max,
        }
    }
}

/// The motor: constants, faults, inputs, load profile and state.
#[derive(Debug, Clone, PartialEq)]
pub struct DcMotor {
    pub params: Params,
    pub faults: Faults,
    /// Armature voltage [V].
    pub voltage: f64,
    /// Load torque [N·m], times the profile's factor at each instant.
    pub load: f64,
    pub profile: LoadProfile,
    x: [f64; 2],
    time: f64,
}

impl DcMotor {
    /// At rest, no current, time 0, a constant load profile.
    pub fn new(params: Params, faults: Faults) -> Self {
        DcMotor {
            params,
            faults,
            voltage: 0.0,
            load: 0.0,
            profile: LoadProfile::constant(),
            x: [0.0, 0.0],
            time: 0.0,
        }
    }

    /// Starts from current `i` [A] and speed `w` [rad/s] at time `t`.
    pub fn set_state(&mut self, i: f64, w: f64, t: f64) {
        self.x = [i, w];
        self.time = t;
    }

    pub fn current(&self) -> f64 {
        self.x[0]
    }

    pub fn speed(&self) -> f64 {
        self.x[1]
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// The load torque at time `t` [N·m]: the input's, shaped by the profile, and the
    /// load fault's.
    pub fn load_at(&self, t: f64) -> f64 {
        self.load * self.profile.at(t) + self.faults.load * self.params.load_fault_max
    }

    /// What the current and speed sensors read: gain error, then offset.
    pub fn measured(&self) -> (f64, f64) {
        self.sense(self.x[0], self.x[1])
    }

    /// What the current and speed sensors read at current `i` and speed `w`.
    pub fn sense(&self, i: f64, w: f64) -> (f64, f64) {
        let p = &self.params;
        let f = &self.faults;
        (
            i * (1.0 + f.current_gain * p.gain_error_max) + f.current_offset * p.current_offset_max,
            w * (1.0 + f.speed_gain * p.gain_error_max) + f.speed_offset * p.speed_offset_max,
        )
    }

    /// Advances by `dt` seconds with the voltage held, in fixed internal steps.
    pub fn step(&mut self, dt: f64) {
        let p = &self.params;
        let e = Effective::of(p, &self.faults);
        let (u, load, profile) = (self.voltage, self.load, &self.profile);
        let eps = p.coulomb_linear_below;
        self.time = integrate(
            &mut self.x,
            self.time,
            dt,
            p.step,
            |t, x| {
                let (i, w) = (x[0], x[1]);
                let coulomb = e.m_f0 * (w / eps).clamp(-1.0, 1.0);
                [
                    (u - e.r * i - e.psi * w - p.k_b * w.abs() * i) / p.l,
                    (e.psi * i - e.m_f1 * w - coulomb - load * profile.at(t) - e.m_extra) / p.j,
                ]
            },
            |_| {},
        );
    }

    /// The steady state (I, ω) at voltage `u` and load `m_l` (plus the load fault's),
    /// turning forward, in
    /// closed form: I = (M_F0 + M_F1·ω + M_L)/Ψ put into the voltage equation gives a
    /// quadratic in ω.
    pub fn steady_state(params: &Params, faults: &Faults, u: f64, m_l: f64) -> (f64, f64) {
        let e = Effective::of(params, faults);
        let a = e.m_f1 / e.psi;
        let b = (e.m_f0 + m_l + e.m_extra) / e.psi;
        // k_b·a·ω² + (R·a + Ψ + k_b·b)·ω + R·b − U = 0
        let qa = params.k_b * a;
        let qb = e.r * a + e.psi + params.k_b * b;
        let qc = e.r * b - u;
        let w = (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
        (a * w + b, w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settle(faults: Faults, u: f64, load: f64) -> DcMotor {
        let mut m = DcMotor::new(Params::default(), faults);
        m.voltage = u;
        m.load = load;
        m.step(0.5);
        m
    }

    #[test]
    fn no_load_steady_state_at_24_v_is_the_benchmarks() {
        // BENCHMARKS: at 24 V and no load I ≈ 0.41 A, ω ≈ 70.6 rad/s.
        let (i, w) = DcMotor::steady_state(&Params::default(), &Faults::default(), 24.0, 0.0);
        assert!(
            (i - 0.41).abs() < 0.005 && (w - 70.6).abs() < 0.1,
            "{i} {w}"
        );
        // Check the closed form against the equations themselves.
        let p = Params::default();
        assert!((p.r * i + p.psi * w + p.k_b * w * i - 24.0).abs() < 1e-9);
        assert!((p.psi * i - p.m_f1 * w - p.m_f0).abs() < 1e-12);
        // The simulation settles there (mechanical time constant ~27 ms).
        let m = settle(Faults::default(), 24.0, 0.0);
        assert!((m.current() - i).abs() < 1e-6, "{}", m.current());
        assert!((m.speed() - w).abs() < 1e-4, "{}", m.speed());
    }

    #[test]
    fn friction_faults_add_the_currents_the_benchmark_gives() {
        let healthy = |u| DcMotor::steady_state(&Params::default(), &Faults::default(), u, 0.0).0;
        let with = |f: Faults, u| DcMotor::steady_state(&Params::default(), &f, u, 0.0).0;
        // +50 % of M_F0 (magnitude 0.25 of a 200 % rise) adds ~0.17 A at 24 V and 60 V.
        let coulomb = Faults {
            coulomb: 0.25,
            ..Faults::default()
        };
        for u in [24.0, 60.0] {
            let d = with(coulomb, u) - healthy(u);
            assert!((0.16..0.18).contains(&d), "{u} V: {d}");
        }
        // +50 % of M_F1 adds ~0.04 A at 24 V and ~0.10 A at 60 V.
        let viscous = Faults {
            viscous: 0.25,
            ..Faults::default()
        };
        let d24 = with(viscous, 24.0) - healthy(24.0);
        let d60 = with(viscous, 60.0) - healthy(60.0);
        assert!((0.035..0.045).contains(&d24), "{d24}");
        assert!((0.09..0.11).contains(&d60), "{d60}");
    }

    #[test]
    fn a_resistance_rise_barely_shows_without_load() {
        let w0 = settle(Faults::default(), 24.0, 0.0).speed();
        let w1 = settle(
            Faults {
                resistance: 0.5,
                ..Faults::default()
            },
            24.0,
            0.0,
        )
        .speed();
        let drop = w0 - w1;
        assert!((0.3..2.0).contains(&drop), "drop {drop} rad/s");
        // Under load the same fault costs far more speed.
        let loaded = |f| settle(f, 24.0, 1.0).speed();
        let drop_loaded = loaded(Faults::default())
            - loaded(Faults {
                resistance: 0.5,
                ..Faults::default()
            });
        assert!(drop_loaded > 4.0 * drop, "{drop_loaded}");
    }

    #[test]
    fn the_electrical_transient_has_its_time_constant() {
        // Rotor blocked by a huge inertia: I rises as (U/R)(1 − e^{−t R/L}), τ = L/R ≈ 4.5 ms.
        let p = Params {
            j: 1e12,
            ..Params::default()
        };
        let tau = p.l / p.r;
        assert!((tau - 4.49e-3).abs() < 1e-4);
        let mut m = DcMotor::new(p, Faults::default());
        m.voltage = 10.0;
        m.step(tau);
        let want = 10.0 / 1.52 * (1.0 - (-1.0f64).exp());
        assert!((m.current() - want).abs() < 1e-3 * want, "{}", m.current());
    }

    #[test]
    fn flux_loss_speeds_the_motor_up_and_sensors_misread() {
        let healthy = settle(Faults::default(), 24.0, 0.0);
        let weak = settle(
            Faults {
                flux_loss: 0.2,
                ..Faults::default()
            },
            24.0,
            0.0,
        );
        assert!(weak.speed() > healthy.speed() + 5.0 && weak.current() > healthy.current());
        let mut m = healthy.clone();
        m.faults.current_offset = 1.0;
        m.faults.speed_gain = 0.5;
        let (i, w) = m.measured();
        assert!((i - (healthy.current() + 0.5)).abs() < 1e-12);
        assert!((w - healthy.speed() * 1.05).abs() < 1e-12);
    }

    #[test]
    fn a_load_step_from_the_profile_slows_the_motor() {
        let mut m = DcMotor::new(Params::default(), Faults::default());
        m.voltage = 24.0;
        m.load = 1.0;
        m.profile = LoadProfile::parse("time,factor\n0,0\n0.5,0\n0.5,1\n").unwrap();
        m.step(0.49);
        let (i0, w0) = DcMotor::steady_state(&m.params, &m.faults, 24.0, 0.0);
        assert!((m.speed() - w0).abs() < 1e-3 && (m.current() - i0).abs() < 1e-4);
        m.step(0.51);
        let (i1, w1) = DcMotor::steady_state(&m.params, &m.faults, 24.0, 1.0);
        assert!((m.speed() - w1).abs() < 1e-3 && (m.current() - i1).abs() < 1e-4);
        assert!(w1 < w0 - 10.0);
    }
}
