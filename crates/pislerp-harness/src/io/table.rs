//! The plain-text tables the commands print (`run`, `estimate`, `broad`, `sweep`).
//!
//! A table is a row of blocks separated by ` | `; a block is a run of columns separated by one
//! space, with an optional caption centred above its column headers. Every column is as wide as
//! its longest cell or header, and a block as wide as its caption if that is longer, so a label of
//! any length keeps every column in line.

/// How the cells of a column sit in its width.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// Text from the left edge (labels).
    Left,
    /// Text against the right edge (numbers).
    Right,
}

#[derive(Debug, Clone)]
struct Block {
    caption: String,
    columns: Vec<(String, Align)>,
}

/// A table being built: blocks of columns, then rows of cells.
#[derive(Debug, Clone, Default)]
pub struct Table {
    blocks: Vec<Block>,
    rows: Vec<Vec<String>>,
}

fn chars(s: &str) -> usize {
    s.chars().count()
}

fn pad(text: &str, width: usize, align: Align) -> String {
    match align {
        Align::Left => format!("{text:<width$}"),
        Align::Right => format!("{text:>width$}"),
    }
}

impl Table {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a block of `columns` (header, alignment) under `caption` (empty: none).
    pub fn block(mut self, caption: &str, columns: &[(&str, Align)]) -> Self {
        let columns = columns.iter().map(|(h, a)| ((*h).to_string(), *a)).collect();
        self.blocks.push(Block { caption: caption.to_string(), columns });
        self
    }

    /// Adds a row: one cell per column, across all blocks in order (missing cells are blank,
    /// extra ones dropped).
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    /// The table as text, one line per row with `\n` after each: the caption line (when a block
    /// has a caption), the header line, the rows. Every line has the same width.
    pub fn render(&self) -> String {
        let columns: Vec<&(String, Align)> = self.blocks.iter().flat_map(|b| &b.columns).collect();
        let cell = |row: &[String], c: usize| row.get(c).map_or("", String::as_str).to_string();
        let mut widths: Vec<usize> = columns
            .iter()
            .enumerate()
            .map(|(c, (h, _))| {
                self.rows.iter().map(|r| chars(&cell(r, c))).chain([chars(h)]).max().unwrap_or(0)
            })
            .collect();
        // A caption wider than its columns widens the block's last column.
        let mut first = 0;
        for b in &self.blocks {
            let n = b.columns.len();
            if n > 0 {
                let inner: usize = widths[first..first + n].iter().sum::<usize>() + n - 1;
                widths[first + n - 1] += chars(&b.caption).saturating_sub(inner);
            }
            first += n;
        }
        let line = |texts: &dyn Fn(usize) -> String| -> String {
            let mut out = Vec::new();
            let mut c = 0;
            for b in &self.blocks {
                let cells: Vec<String> =
                    (c..c + b.columns.len()).map(|k| pad(&texts(k), widths[k], columns[k].1)).collect();
                out.push(cells.join(" "));
                c += b.columns.len();
            }
            out.join(" | ") + "\n"
        };
        let mut text = String::new();
        if self.blocks.iter().any(|b| !b.caption.is_empty()) {
            let mut parts = Vec::new();
            let mut c = 0;
            for b in &self.blocks {
                let n = b.columns.len();
                let width = widths[c..c + n].iter().sum::<usize>() + n.saturating_sub(1);
                parts.push(format!("{:^width$}", b.caption));
                c += n;
            }
            text.push_str(&(parts.join(" | ") + "\n"));
        }
        text.push_str(&line(&|k| columns[k].0.clone()));
        for r in &self.rows {
            text.push_str(&line(&|k| cell(r, k)));
        }
        text
    }
}

/// Asserts that the lines of `text` that belong to a table (from `first_line` on, up to the first
/// empty line or the end) are equally wide and have their ` | ` separators at the same places.
#[cfg(test)]
pub(crate) fn assert_aligned(text: &str, first_line: usize) {
    let lines: Vec<&str> = text.lines().skip(first_line).take_while(|l| !l.is_empty()).collect();
    assert!(lines.len() >= 2, "no table in:\n{text}");
    let bars = |l: &str| -> Vec<usize> {
        let c: Vec<char> = l.chars().collect();
        (1..c.len().saturating_sub(1)).filter(|&i| c[i - 1..=i + 1] == [' ', '|', ' ']).collect()
    };
    for l in &lines {
        assert_eq!(chars(l), chars(lines[0]), "a line of another width:\n{text}");
        assert_eq!(bars(l), bars(lines[0]), "separators out of line:\n{text}");
    }
}

/// A label of 40 characters, as the alignment tests use.
#[cfg(test)]
pub(crate) const LONG_LABEL: &str = "pi-slerp-a-label-of-exactly-forty-chars-";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn widths_follow_the_longest_cell_header_and_caption() {
        let mut t = Table::new()
            .block("", &[("estimator", Align::Left)])
            .block("RMSE (deg)", &[("roll", Align::Right), ("total", Align::Right)]);
        assert_eq!(LONG_LABEL.len(), 40);
        t.row(vec![LONG_LABEL.into(), "0.116".into(), "0.534".into()]);
        t.row(vec!["gyro".into(), "12345.678".into(), "3.495".into()]);
        let text = t.render();
        assert_aligned(&text, 0);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4);
        assert!(lines[1].starts_with("estimator "), "{text}");
        assert!(lines[2].starts_with(LONG_LABEL) && lines[2].ends_with("    0.116 0.534"), "{text}");
        assert!(lines[3].ends_with("12345.678 3.495"), "{text}");
    }

    #[test]
    fn a_long_caption_widens_its_block() {
        let mut t = Table::new().block("a caption longer than its columns", &[("a", Align::Right)]);
        t.row(vec!["1".into()]);
        let text = t.render();
        assert_aligned(&text, 0);
        assert!(text.lines().nth(2).unwrap().ends_with(" 1"), "{text}");
    }

    #[test]
    fn missing_cells_are_blank() {
        let mut t = Table::new()
            .block("", &[("a", Align::Left), ("b", Align::Right)])
            .block("", &[("c", Align::Right)]);
        t.row(vec!["x".into()]);
        assert_aligned(&t.render(), 0);
    }
}
