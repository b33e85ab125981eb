//! A list of components coded together: a physical vector to a network vector and back.

use crate::encoding::Component;

/// The coding of a whole action or goal vector, component by component.
#[derive(Debug, Clone, PartialEq)]
pub struct Codec {
    components: Vec<Component>,
    width: usize,
}

impl Codec {
    pub fn new(components: Vec<Component>) -> Self {
        let width = components.iter().map(|c| c.encoding.width()).sum();
        Codec { components, width }
    }

    /// Number of physical components.
    pub fn dim(&self) -> usize {
        self.components.len()
    }

    /// Number of network units.
    pub fn width(&self) -> usize {
        self.width
    }

    pub fn components(&self) -> &[Component] {
        &self.components
    }

    /// Writes the network code of `physical` into `units`.
    pub fn encode(&self, physical: &[f64], units: &mut [f64]) {
        let mut at = 0;
        for (c, &x) in self.components.iter().zip(physical) {
            let w = c.encoding.width();
            c.encode(x, &mut units[at..at + w]);
            at += w;
        }
    }

    /// Moves every component's code onto the codes it can take (see
    /// [`Component::canonical`]).
    pub fn canonical(&self, units: &mut [f64]) {
        let mut at = 0;
        for c in &self.components {
            let w = c.encoding.width();
            c.canonical(&mut units[at..at + w]);
            at += w;
        }
    }

    /// Writes the physical values coded by `units` into `physical`.
    pub fn decode(&self, units: &[f64], physical: &mut [f64]) {
        let mut at = 0;
        for (c, x) in self.components.iter().zip(physical.iter_mut()) {
            let w = c.encoding.width();
            *x = c.decode(&units[at..at + w]);
            at += w;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::encoding::Encoding;

    #[test]
    fn mixed_widths_are_laid_out_in_order() {
        let mut angle = Component::linear("q", "rad", -3.0, 3.0);
        angle.encoding = Encoding::Sincos;
        let codec = Codec::new(vec![Component::linear("a", "m", 0.0, 2.0), angle]);
        assert_eq!(codec.dim(), 2);
        assert_eq!(codec.width(), 3);
        let mut u = [0.0; 3];
        codec.encode(&[1.5, 0.5], &mut u);
        assert!((u[0] - 0.5).abs() < 1e-12);
        assert!((u[1] - 0.5f64.sin()).abs() < 1e-12);
        assert!((u[2] - 0.5f64.cos()).abs() < 1e-12);
        let mut back = [0.0; 2];
        codec.decode(&u, &mut back);
        assert!((back[0] - 1.5).abs() < 1e-12 && (back[1] - 0.5).abs() < 1e-12);
    }
}
