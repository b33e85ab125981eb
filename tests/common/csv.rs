//! Reading and comparing the CSVs `gdmi fmu simulate` and FMPy write: cells as Booleans,
//! whole numbers or floats, columns by name, and the assertion that two runs wrote the
//! same file (the Reference FMU tests' measure of agreement).

use std::path::Path;

/// A CSV cell: a Boolean, a whole number (compared exactly), or numbers (one, or an
/// array's space-separated values).
#[derive(Debug, PartialEq)]
pub enum Cell {
    Bool(bool),
    Int(i128),
    Floats(Vec<f64>),
}

pub fn cell(s: &str) -> Cell {
    match s {
        "True" => return Cell::Bool(true),
        "False" => return Cell::Bool(false),
        _ => {}
    }
    if let Ok(i) = s.parse::<i128>() {
        return Cell::Int(i);
    }
    Cell::Floats(
        s.split(' ')
            .map(|x| {
                x.parse::<f64>()
                    .unwrap_or_else(|_| panic!("`{s}` is not a CSV cell"))
            })
            .collect(),
    )
}

pub struct Csv {
    pub header: String,
    /// Each row's time cell as written, then its other cells.
    pub rows: Vec<(String, Vec<Cell>)>,
}

pub fn read_csv(path: &Path) -> Csv {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: cannot read: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().expect("a header").to_string();
    let rows = lines
        .map(|l| {
            let mut cells = l.split(',');
            let t = cells.next().unwrap().to_string();
            (t, cells.map(cell).collect())
        })
        .collect();
    Csv { header, rows }
}

impl Csv {
    pub fn column(&self, name: &str) -> usize {
        self.header
            .split(',')
            .position(|h| h.trim_matches('"') == name)
            .unwrap_or_else(|| panic!("no column {name} in {}", self.header))
    }

    /// The time column and the column `name` (a number per row).
    pub fn series(&self, name: &str) -> (Vec<f64>, Vec<f64>) {
        let j = self.column(name) - 1;
        self.rows
            .iter()
            .map(|(t, cells)| {
                let x = match &cells[j] {
                    Cell::Bool(b) => f64::from(u8::from(*b)),
                    Cell::Int(i) => *i as f64,
                    Cell::Floats(v) => v[0],
                };
                (t.parse::<f64>().unwrap(), x)
            })
            .unzip()
    }
}

/// |x - y| relative to the larger magnitude (0 when both are 0).
pub fn rel(x: f64, y: f64) -> f64 {
    if x == y {
        0.0
    } else {
        (x - y).abs() / x.abs().max(y.abs())
    }
}

/// Asserts gdmi's CSV `a` is FMPy's `b`: the same header, rows and time column, Booleans
/// and whole numbers equal, other numbers to 1e-12 relative. Returns the largest
/// relative difference and the number of rows.
pub fn assert_same(label: &str, a: &Csv, b: &Csv) -> (f64, usize) {
    assert_eq!(a.header, b.header, "{label}: header (gdmi, then FMPy)");
    assert_eq!(
        a.rows.len(),
        b.rows.len(),
        "{label}: number of rows (gdmi, then FMPy)"
    );
    let names: Vec<&str> = a.header.split(',').collect();
    let mut worst: f64 = 0.0;
    for (i, ((ta, ra), (tb, rb))) in a.rows.iter().zip(&b.rows).enumerate() {
        assert_eq!(ta, tb, "{label}: row {} time (gdmi, then FMPy)", i + 1);
        assert_eq!(ra.len(), rb.len(), "{label}: row {} width", i + 1);
        for (j, (x, y)) in ra.iter().zip(rb).enumerate() {
            let at = format!("{label}: row {} (t = {ta}) column {}", i + 1, names[j + 1]);
            match (x, y) {
                (Cell::Floats(x), Cell::Floats(y)) => {
                    assert_eq!(x.len(), y.len(), "{at}: array length");
                    for (p, q) in x.iter().zip(y) {
                        let d = rel(*p, *q);
                        assert!(d <= 1e-12, "{at}: gdmi {p:e} vs FMPy {q:e}");
                        worst = worst.max(d);
                    }
                }
                _ => assert_eq!(x, y, "{at} (gdmi, then FMPy)"),
            }
        }
    }
    (worst, a.rows.len())
}
