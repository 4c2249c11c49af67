//! Plain-text tables for the command line, each column as wide as its widest cell, so that
//! the columns stay aligned whatever the lengths of the names in them.

/// How a table's columns are laid out.
#[derive(Debug, Clone, Copy)]
pub struct Layout {
    /// Written before every line.
    pub indent: &'static str,
    /// Written between two columns.
    pub gap: &'static str,
    /// The narrowest a column is padded to, so that short tables keep a steady layout.
    pub min_width: usize,
}

/// The lines of `rows`, every column but the last padded to the widest of its cells (at least
/// `layout.min_width` characters), each line ended by a newline without trailing spaces.
pub fn aligned(rows: &[Vec<String>], layout: Layout) -> String {
    let columns = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..columns)
        .map(|c| {
            rows.iter()
                .filter_map(|row| row.get(c))
                .map(|cell| cell.chars().count())
                .fold(layout.min_width, usize::max)
        })
        .collect();
    let mut out = String::new();
    for row in rows {
        let mut line = String::from(layout.indent);
        for (c, cell) in row.iter().enumerate() {
            if c > 0 {
                line.push_str(layout.gap);
            }
            if c + 1 == row.len() {
                line.push_str(cell);
            } else {
                line.push_str(&format!("{cell:<width$}", width = widths[c]));
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(row: &[&str]) -> Vec<String> {
        row.iter().map(|c| c.to_string()).collect()
    }

    #[test]
    fn columns_start_at_one_place_whatever_the_name_lengths() {
        let rows = vec![
            cells(&["input", "S_i", "S_Ti"]),
            cells(&["a.very_long_uncertain_input_name_deg", "0.500", "0.700"]),
            cells(&["b.k", "0.100", "0.200"]),
        ];
        let text = aligned(
            &rows,
            Layout {
                indent: "",
                gap: " ",
                min_width: 4,
            },
        );
        let starts: Vec<usize> = text.lines().map(|l| l.find('0').unwrap_or(0)).collect();
        assert_eq!(text.lines().next().unwrap().find("S_i"), Some(starts[1]));
        assert_eq!(starts[1], starts[2], "{text}");
        assert!(text.lines().all(|l| l == l.trim_end()), "{text}");
    }

    #[test]
    fn short_columns_are_padded_to_the_minimum_width() {
        let rows = vec![cells(&["a", "b"])];
        let layout = Layout {
            indent: "  ",
            gap: "  ",
            min_width: 5,
        };
        assert_eq!(aligned(&rows, layout), "  a      b\n");
    }
}
