use super::*;
use crate::{Experiment, ModelError, ModelInfo, Variable};

static VARS: [Variable; 4] = [
    Variable::time(),
    Variable::parameter("p", 1.0, "", "offset"),
    Variable::input("u", 2.0, (-10.0, 10.0), "", "rate"),
    Variable::output("y", "", "p + u * elapsed time"),
];

static INFO: ModelInfo = ModelInfo::new(
    "ramp",
    "",
    Experiment {
        start: 0.0,
        stop: 1.0,
        step: 0.5,
    },
    &VARS,
);

/// y = p + ∫u dt; its quirks are named by the `resources` argument.
struct Ramp {
    quirks: Quirks,
}

impl Model for Ramp {
    fn info() -> &'static ModelInfo {
        &INFO
    }
    fn new(resources: Option<&str>) -> Result<Self, ModelError> {
        let named = |q: &str| resources.is_some_and(|r| r.contains(q));
        Ok(Ramp {
            quirks: Quirks {
                discard_before_setup: named("discard"),
                lying_reset: named("lying"),
                prints_stdout: named("prints"),
            },
        })
    }
    fn initialize(&mut self, v: &mut [f64], _start_time: f64) -> Result<(), ModelError> {
        v[3] = v[1];
        Ok(())
    }
    fn step(&mut self, v: &mut [f64], _t: f64, h: f64) -> Result<(), ModelError> {
        v[3] += v[2] * h;
        Ok(())
    }
    fn quirks(&self) -> Quirks {
        self.quirks
    }
}

fn slave(quirks: &str) -> Slave<Ramp> {
    Slave::new(Some(quirks.to_string()), Box::new(|_, _| {})).unwrap()
}

/// Sets p and u (before set-up when `early`), runs two steps of 0.5 and returns
/// (time, y) after each communication point.
fn run(s: &mut Slave<Ramp>, p: f64, u: f64, early: bool) -> Vec<(f64, f64)> {
    let mut points = Vec::new();
    let mut read = |s: &mut Slave<Ramp>| {
        let mut y = [0.0];
        assert_eq!(s.get(&[3], &mut y), Status::Ok);
        points.push((s.time(), y[0]));
    };
    if early {
        assert_eq!(s.set(&[1, 2], &[p, u]), Status::Ok);
    }
    assert_eq!(s.setup(0.0, Some(1.0)), Status::Ok);
    if !early {
        assert_eq!(s.set(&[1], &[p]), Status::Ok);
    }
    assert_eq!(s.enter_initialization(), Status::Ok);
    if !early {
        assert_eq!(s.set(&[2], &[u]), Status::Ok);
    }
    assert_eq!(s.exit_initialization(), Status::Ok);
    read(s);
    for t in [0.0, 0.5] {
        assert_eq!(s.do_step(t, 0.5), Status::Ok);
        read(s);
    }
    points
}

#[test]
fn without_quirks_a_reset_instance_repeats_its_run() {
    let mut s = slave("");
    let first = run(&mut s, 3.0, 4.0, true);
    assert_eq!(first, [(0.0, 3.0), (0.5, 5.0), (1.0, 7.0)]);
    assert_eq!(s.terminate(), Status::Ok);
    assert_eq!(s.reset(), Status::Ok);
    assert_eq!(run(&mut s, 3.0, 4.0, true), first);
    assert_eq!(s.get_integer("get", &[], &mut []), Status::Ok);
    assert_eq!(s.get_integer("get", &[0], &mut [0]), Status::Error);
    assert_eq!(s.mode(), Mode::Failed);
}

#[test]
fn discard_before_setup_forgets_only_what_was_set_before_it() {
    let mut s = slave("discard");
    // p and u go back to their starts, 1 and 2.
    assert_eq!(
        run(&mut s, 3.0, 4.0, true),
        [(0.0, 1.0), (0.5, 2.0), (1.0, 3.0)]
    );
    assert_eq!(s.reset(), Status::Ok);
    assert_eq!(
        run(&mut s, 3.0, 4.0, false),
        [(0.0, 3.0), (0.5, 5.0), (1.0, 7.0)]
    );
}

#[test]
fn a_lying_reset_says_ok_but_the_next_runs_compute_nothing() {
    let mut s = slave("lying");
    assert_eq!(
        run(&mut s, 3.0, 4.0, true),
        [(0.0, 3.0), (0.5, 5.0), (1.0, 7.0)]
    );
    assert_eq!(s.terminate(), Status::Ok);
    for _ in 0..2 {
        assert_eq!(s.reset(), Status::Ok);
        assert_eq!(s.mode(), Mode::Instantiated);
        assert_eq!(
            run(&mut s, 0.0, 1.0, true),
            [(0.0, 7.0), (0.0, 7.0), (0.0, 7.0)]
        );
        assert_eq!(s.terminate(), Status::Ok);
    }
}
