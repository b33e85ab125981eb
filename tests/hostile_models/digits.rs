//! One digit edits of the parameters are refused.

use super::*;

#[test]
fn one_digit_edits_of_the_parameters_are_refused() {
    let t = trained();
    let mut cases = vec![];
    let mismatch = "checksum mismatch: the file was changed after gdmi wrote it";
    for (name, b) in digit_edits(&t.arm, "\"params\": [\n", b']', &[0, 7, 101, 555, 1999]) {
        cases.push(refused(&name, Kind::Goal, b, mismatch));
    }
    for (name, b) in digit_edits(&t.tank, "\"params\": [\n", b']', &[3, 250, 4000]) {
        cases.push(refused(&name, Kind::Diagnosis, b, mismatch));
    }
    for (name, b) in digit_edits(&t.tank, "\"input_scale\": [", b']', &[2, 40]) {
        cases.push(refused(&name, Kind::Diagnosis, b, mismatch));
    }
    for (name, b) in digit_edits(&t.tank, "\"threshold\": ", b',', &[0]) {
        cases.push(refused(&name, Kind::Diagnosis, b, mismatch));
    }
    check(cases, "digit", 11);
}

pub(crate) type Forgery = Box<dyn Fn(&mut Model)>;

/// A field out of its domain, the checksum recomputed: the field is named.
pub(crate) fn diagnosis_forgeries() -> Vec<(&'static str, &'static str, Forgery)> {
    fn d(m: &mut Model) -> &mut gdmi_diagnosis::DiagnosisModel {
        m.diagnosis.as_mut().unwrap()
    }
    vec![
        ("input_scale 0", "`diagnosis.input_scale[3]`: expected a finite number at least the symptom's noise standard deviation", Box::new(|m| d(m).input_scale[3] = 0.0)),
        ("a negated scale", "`diagnosis.input_scale[0]`: expected", Box::new(|m| d(m).input_scale[0] *= -1.0)),
        ("every scale negated", "`diagnosis.input_scale[0]`: expected", Box::new(|m| d(m).input_scale.iter_mut().for_each(|s| *s = -*s))),
        ("a scale below the noise", "`diagnosis.input_scale[5]`: expected", Box::new(|m| d(m).input_scale[5] = 1e-3)),
        ("input_mean 1e308", "`diagnosis.input_mean[2]`: expected the mean of the training symptoms, a finite number of magnitude at most 1e150, found 1e308", Box::new(|m| d(m).input_mean[2] = 1e308)),
        ("input_mean far from healthy", "`diagnosis.input_mean[7]`: expected the mean of the training symptoms, within 1000000 input scales", Box::new(|m| { let s = d(m).input_scale[7]; d(m).input_mean[7] += 2e6 * s; })),
        ("nominal -1e300", "`diagnosis.nominal[1]`: expected the healthy machine's symptom", Box::new(|m| d(m).nominal[1] = -1e300)),
        ("threshold -1", "`diagnosis.threshold`: expected", Box::new(|m| d(m).threshold = -1.0)),
        ("threshold 0", "`diagnosis.threshold`: expected", Box::new(|m| d(m).threshold = 0.0)),
        ("threshold doubled", "`diagnosis.threshold`: expected", Box::new(|m| d(m).threshold *= 2.0)),
        // The shipped three-tank's symptoms get their noise from its sensors: a standard
        // deviation that is not what its sensor gives is refused as such.
        ("noise std 0", "`diagnosis.noise.std[4]`: expected", Box::new(|m| d(m).noise.std[4] = 0.0)),
        ("a sensor's noise moved", "`diagnosis.noise.std[0]`: expected", Box::new(|m| d(m).noise.sensors[0].noise *= 2.0)),
        ("a reading past the run", "`diagnosis.noise.sensors[1].reads[0].weights`: expected weights on the run's 321 samples", Box::new(|m| d(m).noise.sensors[1].reads[0].first = usize::MAX)),
        // Consistent within the file (a sensor at half its noise, its symptoms' too), but
        // not the spec's.
        ("other noise", "trained under the noise", Box::new(|m| {
            let n = &mut d(m).noise;
            n.sensors[0].noise *= 0.5;
            let read: Vec<usize> = n.sensors[0].reads.iter().map(|r| r.symptom).collect();
            for j in read {
                n.std[j] *= 0.5;
            }
        })),
        ("max_faults 11", "`diagnosis.max_faults`: expected 3", Box::new(|m| d(m).max_faults = 11)),
        ("net inputs", "`diagnosis.net.inputs`: expected 27", Box::new(|m| d(m).net.inputs = 26)),
        ("net outputs", "`diagnosis.net.outputs`: expected", Box::new(|m| d(m).net.outputs += 1)),
        ("a huge hidden layer", "`diagnosis.net.hidden`: expected [6]", Box::new(|m| d(m).net.hidden = vec![1 << 40])),
        ("a huge hidden layer in the settings too", "`diagnosis.params`: expected", Box::new(|m| { d(m).net.hidden = vec![1 << 40]; d(m).settings.hidden = vec![1 << 40]; })),
        ("sigmoid hidden units", "`diagnosis.net.hidden_activation`: expected tanh, found sigmoid", Box::new(|m| d(m).net.hidden_activation = gdmi_core::Activation::Sigmoid)),
        ("a parameter missing", "`diagnosis.params`: expected", Box::new(|m| { d(m).params.pop(); })),
        ("input_mean one short", "`diagnosis.input_mean`: expected 27 numbers", Box::new(|m| { d(m).input_mean.pop(); })),
        ("nominal one long", "`diagnosis.nominal`: expected 27 numbers", Box::new(|m| d(m).nominal.push(1.0))),
        ("a group of one", "`diagnosis.groups[0]`: expected a group of two or more causes", Box::new(|m| d(m).groups = vec![vec![2]])),
        ("a group past the causes", "`diagnosis.groups[0][1]`: expected a cause index below 11", Box::new(|m| d(m).groups = vec![vec![2, 99]])),
        ("overlapping groups", "`diagnosis.groups[1][0]`: expected a cause in no other group", Box::new(|m| d(m).groups = vec![vec![1, 2], vec![2, 3]])),
        ("false_alarm 0.9", "`diagnosis.settings.false_alarm`: expected a probability above 0 and below 0.5", Box::new(|m| d(m).settings.false_alarm = 0.9)),
        ("candidates 0", "`diagnosis.settings.candidates`: expected at least 1", Box::new(|m| d(m).settings.candidates = 0)),
        ("scenarios 0", "`diagnosis.settings.scenarios`: expected at least 1", Box::new(|m| d(m).settings.scenarios = 0)),
        ("most scenarios failed", "`diagnosis.plant_failures`: expected at most half", Box::new(|m| d(m).plant_failures = 30)),
        ("more calls than training makes", "`diagnosis.training_calls`: expected at most", Box::new(|m| d(m).training_calls = 1_000_000)),
        ("another seed in training", "`training.seed`: expected diagnosis.seed", Box::new(|m| m.training.seed += 1)),
        ("parameters outside the diagnoser", "`params`: expected []", Box::new(|m| m.params = vec![0.5])),
    ]
}
