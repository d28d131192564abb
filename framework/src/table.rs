//! A benchmark's results as one table: the console shows it aligned, the CSV
//! keeps it whole, both from the same column list (so that neither can lose or
//! reorder a column the other has).

use crate::{err, Result};
use std::path::Path;

pub struct Table {
    /// The first CSV line, `renderer,<GL_RENDERER>`, where the measure ran on GL:
    /// every report names its renderer.
    renderer: Option<String>,
    columns: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table of measures made on the GL renderer `renderer`.
    pub fn new(renderer: &str, columns: &[&str]) -> Self {
        Self {
            renderer: Some(renderer.to_string()),
            ..Self::cpu(columns)
        }
    }

    /// A table of measures made on the CPU alone (no renderer line).
    pub fn cpu(columns: &[&str]) -> Self {
        Self {
            renderer: None,
            columns: columns.iter().map(|c| c.to_string()).collect(),
            rows: vec![],
        }
    }

    /// Adds a row: one cell per column, in order.
    pub fn row(&mut self, cells: Vec<String>) {
        assert_eq!(
            cells.len(),
            self.columns.len(),
            "a row of {} cells for the columns {:?}",
            cells.len(),
            self.columns
        );
        self.rows.push(cells);
    }

    /// The CSV text: the renderer's line, the header, the rows (commas in a cell
    /// become semicolons).
    pub fn csv(&self) -> String {
        let line = |cells: &[String]| {
            cells
                .iter()
                .map(|c| c.replace(',', ";"))
                .collect::<Vec<_>>()
                .join(",")
        };
        let mut out = match &self.renderer {
            Some(r) => format!("renderer,{}\n", r.replace(',', ";")),
            None => String::new(),
        };
        for r in std::iter::once(&self.columns).chain(&self.rows) {
            out.push_str(&line(r));
            out.push('\n');
        }
        out
    }

    pub fn write_csv(&self, path: &Path) -> Result<()> {
        std::fs::write(path, self.csv()).map_err(|e| err!("{}: {e}", path.display()))
    }

    /// The aligned text: each column as wide as its widest cell, numbers to the right.
    pub fn aligned(&self) -> String {
        let all: Vec<&str> = self.columns.iter().map(String::as_str).collect();
        self.aligned_only(&all)
    }

    /// [`Table::aligned`] of the columns named `shown` only, in that order (a
    /// console narrower than the CSV); an unknown name is a bug of the caller.
    pub fn aligned_only(&self, shown: &[&str]) -> String {
        let index: Vec<usize> = shown
            .iter()
            .map(|c| {
                self.columns
                    .iter()
                    .position(|k| k == c)
                    .unwrap_or_else(|| panic!("no column {c} in {:?}", self.columns))
            })
            .collect();
        let pick = |r: &Vec<String>| index.iter().map(|&i| r[i].clone()).collect::<Vec<_>>();
        Self {
            renderer: None,
            columns: pick(&self.columns),
            rows: self.rows.iter().map(pick).collect(),
        }
        .aligned_all()
    }

    fn aligned_all(&self) -> String {
        let widths: Vec<usize> = (0..self.columns.len())
            .map(|i| {
                std::iter::once(&self.columns)
                    .chain(&self.rows)
                    .map(|r| r[i].chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        // A column of numbers is right-aligned, its header too.
        let numeric: Vec<bool> = (0..self.columns.len())
            .map(|i| !self.rows.is_empty() && self.rows.iter().all(|r| r[i].parse::<f64>().is_ok()))
            .collect();
        let mut out = String::new();
        for r in std::iter::once(&self.columns).chain(&self.rows) {
            let cells: Vec<String> = r
                .iter()
                .zip(widths.iter().zip(&numeric))
                .map(|(c, (&w, &right))| {
                    if right {
                        format!("{c:>w$}")
                    } else {
                        format!("{c:<w$}")
                    }
                })
                .collect();
            out.push_str(cells.join("  ").trim_end());
            out.push('\n');
        }
        out
    }
}

/// The Pareto front of `(cost, error, what)` points: by increasing cost (then
/// error), each point more accurate than every cheaper one.
pub fn pareto_front<T>(mut points: Vec<(f64, f64, T)>) -> Vec<(f64, f64, T)> {
    points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut best = f64::INFINITY;
    points.retain(|p| {
        let on = p.1 < best;
        best = best.min(p.1);
        on
    });
    points
}

/// Prints a benchmark's report: its heading with the GL renderer, its tables
/// aligned, its summary lines, and where the files went.
pub fn print_report(lab: &str, renderer: &str, tables: &[&Table], summary: &[String], out: &Path) {
    println!("{lab} benchmark (GL renderer: {renderer})");
    for t in tables {
        print!("{}", t.aligned());
    }
    for s in summary {
        println!("{s}");
    }
    println!("wrote {}", out.display());
}
