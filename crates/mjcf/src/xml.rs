//! A minimal indenting XML writer (elements, attributes, comments), enough for MJCF.

use std::fmt::Write;

/// XML text under construction.
#[derive(Debug, Default)]
pub(crate) struct Xml {
    out: String,
    depth: usize,
}

/// Attributes of an element, in order.
pub(crate) type Attrs<'a> = &'a [(&'a str, String)];

impl Xml {
    fn indent(&mut self) {
        for _ in 0..self.depth {
            self.out.push_str("  ");
        }
    }

    fn tag(&mut self, name: &str, attrs: Attrs, end: &str) {
        self.indent();
        let _ = write!(self.out, "<{name}");
        for (k, v) in attrs {
            let _ = write!(self.out, " {k}=\"{}\"", escape(v));
        }
        self.out.push_str(end);
        self.out.push('\n');
    }

    /// `<name attrs>`, the children follow until [`Xml::close`].
    pub(crate) fn open(&mut self, name: &str, attrs: Attrs) {
        self.tag(name, attrs, ">");
        self.depth += 1;
    }

    /// `<name attrs/>`.
    pub(crate) fn empty(&mut self, name: &str, attrs: Attrs) {
        self.tag(name, attrs, "/>");
    }

    /// `</name>`.
    pub(crate) fn close(&mut self, name: &str) {
        self.depth = self.depth.saturating_sub(1);
        self.indent();
        let _ = writeln!(self.out, "</{name}>");
    }

    /// `<!-- text -->`, one line per line of `text` (`--` is not allowed in comments and is
    /// replaced by `-`).
    pub(crate) fn comment(&mut self, text: &str) {
        for line in text.lines() {
            self.indent();
            let _ = writeln!(self.out, "<!-- {} -->", line.replace("--", "-"));
        }
    }

    /// The finished text.
    pub(crate) fn finish(self) -> String {
        self.out
    }
}

/// Escapes the five XML special characters.
pub(crate) fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            _ => o.push(c),
        }
    }
    o
}

/// Numbers separated by spaces, each in the shortest form that reads back exactly
/// (exponent notation below 1e-4 and from 1e15 on).
pub(crate) fn nums(values: &[f64]) -> String {
    let mut s = String::new();
    for (k, v) in values.iter().enumerate() {
        if k > 0 {
            s.push(' ');
        }
        if *v == 0.0 || (v.abs() >= 1e-4 && v.abs() < 1e15) {
            let _ = write!(s, "{v}");
        } else {
            let _ = write!(s, "{v:e}");
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_exactly() {
        let v = [0.1 + 0.2, -1.0 / 3.0, 6.02e23, 1e-300, 0.0];
        let text = nums(&v);
        let back: Vec<f64> = text.split(' ').map(|t| t.parse().unwrap()).collect();
        assert_eq!(back, v);
    }

    #[test]
    fn attributes_are_escaped() {
        let mut x = Xml::default();
        x.empty("a", &[("name", "<\"&'>".to_string())]);
        assert_eq!(x.finish(), "<a name=\"&lt;&quot;&amp;&apos;&gt;\"/>\n");
    }
}
