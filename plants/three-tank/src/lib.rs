//! The three-tank machine (Amira DTS200, the COSY fault-diagnosis benchmark).
//!
//! Pump 1 fills tank 1, pump 2 fills tank 2; tank 1 drains into tank 3, tank 3 into
//! tank 2, tank 2 to the outside, through pipes of section `s` with Torricelli flows.
//! Faults are magnitudes in [0, 1]: a leak in each tank, clogging of each pipe, loss of
//! each pump, a bias of each level sensor. Levels clamp at the tank height (overflow)
//! and at the bottom. Plain Rust, no FMI: the FMU and the built-in plant both step this.

pub mod diagnosis;

use gdmi_ode::integrate;

/// The machine's constants (DTS200 values by default). Lengths in cm, time in s.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// Cross-section of each tank [cm²].
    pub area: f64,
    /// Section of the connecting and outflow pipes [cm²].
    pub pipe: f64,
    /// Outflow coefficients of the pipes 1→3, 3→2 and 2→out.
    pub az13: f64,
    pub az32: f64,
    pub az20: f64,
    /// Gravity [cm/s²].
    pub g: f64,
    /// Tank height [cm]: levels clamp there.
    pub height: f64,
    /// Largest pump flow [cm³/s]; commanded flows clamp to [0, q_max].
    pub q_max: f64,
    /// Sensor bias at fault magnitude 1 [cm].
    pub bias_max: f64,
    /// Below this level difference [cm] a Torricelli flow is linear, so that equal levels
    /// do not chatter.
    pub linear_below: f64,
    /// The integrator's fixed step [s].
    pub step: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            area: 154.0,
            pipe: 0.5,
            az13: 0.46,
            az32: 0.45,
            az20: 0.60,
            g: 981.0,
            height: 62.0,
            q_max: 150.0,
            bias_max: 5.0,
            linear_below: 0.1,
            step: 1.0,
        }
    }
}

/// Fault magnitudes, each in [0, 1]; all zero is the healthy machine.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Faults {
    /// Leaks of tanks 1..3: the leak's section is `leak · pipe`.
    pub leak: [f64; 3],
    /// Clogging of the pipes 1→3, 3→2, 2→out: the pipe keeps `1 − clog` of its flow.
    pub clog13: f64,
    pub clog32: f64,
    pub clog20: f64,
    /// Loss of pumps 1 and 2: the pump delivers `1 − loss` of its commanded flow.
    pub pump_loss: [f64; 2],
    /// Biases of level sensors 1..3: the sensor reads `h + bias · bias_max`.
    pub bias: [f64; 3],
}

/// The flows between tanks at one instant [cm³/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flows {
    pub q13: f64,
    pub q32: f64,
    pub q20: f64,
    pub leak: [f64; 3],
}

/// State width of the integrator: three levels, then the volumes that left through the
/// outflow pipe, through the leaks, and that the pumps delivered (for mass balance).
const N: usize = 6;

/// The machine: its constants, faults, inputs and state.
#[derive(Debug, Clone, PartialEq)]
pub struct ThreeTank {
    pub params: Params,
    pub faults: Faults,
    /// Commanded pump flows [cm³/s].
    pub q: [f64; 2],
    x: [f64; N],
    /// Volume removed by clamping at the tank height (overflow) [cm³].
    overflow: f64,
    time: f64,
}

impl ThreeTank {
    /// Empty tanks at time 0.
    pub fn new(params: Params, faults: Faults) -> Self {
        ThreeTank {
            params,
            faults,
            q: [0.0, 0.0],
            x: [0.0; N],
            overflow: 0.0,
            time: 0.0,
        }
    }

    /// Starts from the levels `h` [cm] at time `t`, forgetting the volume tallies.
    pub fn set_levels(&mut self, h: [f64; 3], t: f64) {
        self.x = [h[0], h[1], h[2], 0.0, 0.0, 0.0];
        self.overflow = 0.0;
        self.time = t;
        let height = self.params.height;
        self.overflow += clamp_levels(&mut self.x, height) * self.params.area;
    }

    /// True levels h1..h3 [cm].
    pub fn levels(&self) -> [f64; 3] {
        [self.x[0], self.x[1], self.x[2]]
    }

    /// What the level sensors read [cm]: the level plus the sensor's bias.
    pub fn measured(&self) -> [f64; 3] {
        self.sense(self.levels())
    }

    /// What the level sensors read at levels `h` [cm].
    pub fn sense(&self, h: [f64; 3]) -> [f64; 3] {
        let b = self.params.bias_max;
        [0, 1, 2].map(|i| h[i] + self.faults.bias[i] * b)
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// Volumes [cm³] that left through the outflow pipe and the leaks, that the pumps
    /// delivered, and that overflowed, since the levels were last set.
    pub fn tallies(&self) -> (f64, f64, f64, f64) {
        (self.x[3], self.x[4], self.x[5], self.overflow)
    }

    /// The flows at the present levels.
    pub fn flows(&self) -> Flows {
        flows(&self.params, &self.faults, &self.levels())
    }

    /// Advances by `dt` seconds with the pump flows held, in fixed internal steps.
    pub fn step(&mut self, dt: f64) {
        let p = &self.params;
        let f = &self.faults;
        let q_in = [0, 1].map(|i| self.q[i].clamp(0.0, p.q_max) * (1.0 - f.pump_loss[i]));
        let height = p.height;
        let area = p.area;
        let mut overflow = 0.0;
        self.time = integrate(
            &mut self.x,
            self.time,
            dt,
            p.step,
            |_, x| {
                let fl = flows(p, f, &[x[0], x[1], x[2]]);
                [
                    (q_in[0] - fl.q13 - fl.leak[0]) / area,
                    (q_in[1] + fl.q32 - fl.q20 - fl.leak[1]) / area,
                    (fl.q13 - fl.q32 - fl.leak[2]) / area,
                    fl.q20,
                    fl.leak.iter().sum(),
                    q_in[0] + q_in[1],
                ]
            },
            |x| overflow += clamp_levels(x, height) * area,
        );
        self.overflow += overflow;
    }

    /// The healthy steady state [cm] for pump flows `q1`, `q2` (no leaks), in closed
    /// form: tank 2 passes everything, tank 3 passes pump 1's flow.
    pub fn steady_state(params: &Params, faults: &Faults, q1: f64, q2: f64) -> [f64; 3] {
        let p = params;
        let q1 = q1 * (1.0 - faults.pump_loss[0]);
        let q2 = q2 * (1.0 - faults.pump_loss[1]);
        let head = |q: f64, az: f64, clog: f64| {
            let v = q / ((1.0 - clog) * az * p.pipe);
            v * v / (2.0 * p.g)
        };
        let h2 = head(q1 + q2, p.az20, faults.clog20);
        let h3 = h2 + head(q1, p.az32, faults.clog32);
        let h1 = h3 + head(q1, p.az13, faults.clog13);
        [h1, h2, h3]
    }
}

/// Clamps the levels of `x` to [0, height]; returns the level removed at the top [cm].
fn clamp_levels(x: &mut [f64; N], height: f64) -> f64 {
    let mut removed = 0.0;
    for h in x.iter_mut().take(3) {
        if *h > height {
            removed += *h - height;
            *h = height;
        } else if *h < 0.0 {
            *h = 0.0;
        }
    }
    removed
}

/// `sgn(dh)·sqrt(2g|dh|)`, linear below `linear_below` (continuous there).
#[inline(always)]
fn torricelli(p: &Params, dh: f64) -> f64 {
    let d = p.linear_below;
    if dh.abs() >= d {
        dh.signum() * (2.0 * p.g * dh.abs()).sqrt()
    } else {
        (2.0 * p.g * d).sqrt() * dh / d
    }
}

// Inlined, and written out rather than with `array::map` (which the compiler left as a
// call): the right-hand side runs four times per integrator step. The same operations
// in the same order, so the same bits.
#[inline(always)]
fn flows(p: &Params, f: &Faults, h: &[f64; 3]) -> Flows {
    let h = [h[0].max(0.0), h[1].max(0.0), h[2].max(0.0)];
    let leak = |i: usize| f.leak[i] * p.pipe * torricelli(p, h[i]);
    Flows {
        q13: (1.0 - f.clog13) * p.az13 * p.pipe * torricelli(p, h[0] - h[2]),
        q32: (1.0 - f.clog32) * p.az32 * p.pipe * torricelli(p, h[2] - h[1]),
        q20: (1.0 - f.clog20) * p.az20 * p.pipe * torricelli(p, h[1]),
        leak: [leak(0), leak(1), leak(2)],
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    fn run(faults: Faults, q: [f64; 2], seconds: f64) -> ThreeTank {
        let mut m = ThreeTank::new(Params::default(), faults);
        m.q = q;
        m.step(seconds);
        m
    }

    #[test]
    fn the_healthy_steady_state_is_the_benchmarks() {
        // Hand-derived: h2 = (50 / (0.6·0.5))² / 1962 = 14.158; h3 = h2 + (25/0.225)²/1962
        // = 20.450; h1 = h3 + (25/0.23)²/1962 = 26.472 (BENCHMARKS: about 26.5, 14.2, 20.4).
        let ss = ThreeTank::steady_state(&Params::default(), &Faults::default(), 25.0, 25.0);
        let want = [26.472, 14.158, 20.450];
        for i in 0..3 {
            assert!((ss[i] - want[i]).abs() < 2e-3, "{ss:?}");
        }
        // The simulation settles there from empty tanks (slowest time constant ~416 s).
        let m = run(Faults::default(), [25.0, 25.0], 6000.0);
        for i in 0..3 {
            assert!((m.levels()[i] - ss[i]).abs() < 1e-3, "{:?}", m.levels());
        }
    }

    #[test]
    fn mass_is_conserved_with_leaks_and_clogging() {
        let faults = Faults {
            leak: [0.2, 0.1, 0.3],
            clog32: 0.4,
            pump_loss: [0.1, 0.0],
            ..Faults::default()
        };
        let m = run(faults, [40.0, 10.0], 500.0);
        let (out, leaked, pumped, overflow) = m.tallies();
        let stored: f64 = m.levels().iter().sum::<f64>() * 154.0;
        assert!(leaked > 100.0 && out > 100.0, "the flows are not trivial");
        assert!(
            (pumped - (stored + out + leaked + overflow)).abs() < 1e-8 * pumped,
            "pumped {pumped}, stored {stored}, out {out}, leaked {leaked}, overflow {overflow}"
        );
        // The pumps delivered 0.9·40 + 10 for 500 s.
        assert!((pumped - 46.0 * 500.0).abs() < 1e-9);
    }

    #[test]
    fn levels_clamp_at_the_tank_height_and_the_overflow_is_counted() {
        // Pump 1 at its maximum with the 1→3 pipe nearly shut fills tank 1 to the brim.
        let m = run(
            Faults {
                clog13: 0.95,
                ..Faults::default()
            },
            [150.0, 0.0],
            2000.0,
        );
        assert_eq!(m.levels()[0], 62.0);
        let (out, leaked, pumped, overflow) = m.tallies();
        assert!(overflow > 0.0);
        let stored: f64 = m.levels().iter().sum::<f64>() * 154.0;
        assert!((pumped - (stored + out + leaked + overflow)).abs() < 1e-8 * pumped);
        // Commanded flows above the pump's maximum are clamped.
        let m = run(Faults::default(), [1000.0, 0.0], 10.0);
        assert!((m.tallies().2 - 1500.0).abs() < 1e-9);
    }

    #[test]
    fn faults_shift_the_steady_state_the_way_the_benchmark_says() {
        let healthy = run(Faults::default(), [25.0, 25.0], 6000.0).levels();
        // A leak in tank 2 and a loss of pump 2 both lower every level.
        let leak2 = run(
            Faults {
                leak: [0.0, 0.2, 0.0],
                ..Faults::default()
            },
            [25.0, 25.0],
            6000.0,
        )
        .levels();
        let loss2 = run(
            Faults {
                pump_loss: [0.0, 0.3],
                ..Faults::default()
            },
            [25.0, 25.0],
            6000.0,
        )
        .levels();
        for i in 0..3 {
            assert!(leak2[i] < healthy[i] - 0.5 && loss2[i] < healthy[i] - 0.5);
        }
        // With pump loss there is no leak, so the closed form still holds.
        let ss = ThreeTank::steady_state(
            &Params::default(),
            &Faults {
                pump_loss: [0.0, 0.3],
                ..Faults::default()
            },
            25.0,
            25.0,
        );
        for i in 0..3 {
            assert!((loss2[i] - ss[i]).abs() < 1e-3);
        }
        // A sensor bias moves the reading, not the level.
        let mut m = run(Faults::default(), [25.0, 25.0], 100.0);
        let h = m.levels();
        m.faults.bias = [1.0, 0.0, 0.5];
        assert_eq!(m.measured(), [h[0] + 5.0, h[1], h[2] + 2.5]);
    }

    #[test]
    fn equal_levels_do_not_chatter() {
        let mut m = ThreeTank::new(Params::default(), Faults::default());
        m.set_levels([30.0, 30.0, 30.0], 0.0);
        let f = m.flows();
        assert_eq!(f.q13, 0.0);
        assert_eq!(f.q32, 0.0);
        // Near equal levels the flow is small and continuous at the linear threshold.
        let p = Params::default();
        let below = torricelli(&p, 0.1 - 1e-12);
        let above = torricelli(&p, 0.1);
        assert!((below - above).abs() < 1e-9);
    }
}
