//! The jammed component: held from the call after the jam, at a given angle or where it
//! is, and freed again by a reset.

use super::*;

#[test]
fn a_jammed_component_is_held_from_the_call_after_the_jam() {
    let mut inner = TwoLink::default();
    let mut jam = Jammed::new(&mut inner, 1, Some(0.5), 2);
    let mut o = [0.0; 2];
    let mut at = |jam: &mut Jammed, q2: f64| {
        jam.execute(&[0.3, q2], &mut o).unwrap();
        o
    };
    let free = at(&mut jam, -1.0);
    assert_ne!(free, at(&mut jam, 0.5 + 0.9), "still free on call 2");
    let held = at(&mut jam, -1.0);
    let mut reference = [0.0; 2];
    TwoLink::default()
        .execute(&[0.3, 0.5], &mut reference)
        .unwrap();
    assert_eq!(held, reference, "call 3 sees the jammed value");
    jam.reset();
    assert_eq!(at(&mut jam, -1.0), free, "reset undoes the jam");
    // Jammed where it is: at the angle of the last free call.
    let mut inner = TwoLink::default();
    let mut jam = Jammed::new(&mut inner, 1, None, 2);
    at(&mut jam, -1.0);
    assert_eq!(jam.value(), None);
    at(&mut jam, 0.5);
    assert_eq!(jam.value(), Some(0.5));
    assert_eq!(at(&mut jam, -1.0), reference);
    jam.reset();
    assert_eq!(jam.value(), None, "reset forgets where it jammed");
}
