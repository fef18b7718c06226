//! A small XML reader for the tests, written independently of the exporter's writer:
//! elements, attributes (quoted, with the five standard entities), comments and the XML
//! declaration. Anything else (text content, CDATA, doctype) is rejected, as is any
//! mismatched or unclosed tag.

#![allow(dead_code)]

/// An element with its attributes and children, in document order.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Element>,
}

impl Element {
    /// The value of attribute `key`.
    pub fn attr(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// The numbers of attribute `key`, split on whitespace.
    pub fn numbers(&self, key: &str) -> Vec<f64> {
        self.attr(key)
            .unwrap_or_else(|| panic!("<{}> has no attribute {key}", self.name))
            .split_whitespace()
            .map(|t| {
                t.parse()
                    .unwrap_or_else(|_| panic!("{key}: {t:?} is not a number"))
            })
            .collect()
    }

    /// Every element of the subtree (itself included), depth first.
    pub fn descendants(&self) -> Vec<&Element> {
        let mut out = vec![self];
        for c in &self.children {
            out.extend(c.descendants());
        }
        out
    }

    /// The elements named `name` in the subtree.
    pub fn all(&self, name: &str) -> Vec<&Element> {
        self.descendants()
            .into_iter()
            .filter(|e| e.name == name)
            .collect()
    }

    /// The direct children named `name`.
    pub fn kids(&self, name: &str) -> Vec<&Element> {
        self.children.iter().filter(|e| e.name == name).collect()
    }

    /// The element of the subtree named `name` with attribute `name = value`.
    pub fn find(&self, name: &str, value: &str) -> &Element {
        self.all(name)
            .into_iter()
            .find(|e| e.attr("name") == Some(value))
            .unwrap_or_else(|| panic!("no <{name} name=\"{value}\">"))
    }
}

/// Parses a document with exactly one root element.
pub fn parse(text: &str) -> Result<Element, String> {
    let mut p = Parser {
        s: text.as_bytes(),
        i: 0,
    };
    p.skip_misc()?;
    let root = p.element()?;
    p.skip_misc()?;
    if p.i != p.s.len() {
        return Err(format!("content after the root element at byte {}", p.i));
    }
    Ok(root)
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn peek(&self, t: &str) -> bool {
        self.s[self.i..].starts_with(t.as_bytes())
    }

    fn expect(&mut self, t: &str) -> Result<(), String> {
        if self.peek(t) {
            self.i += t.len();
            Ok(())
        } else {
            Err(format!("expected {t:?} at byte {}", self.i))
        }
    }

    fn skip_ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }

    /// Whitespace, comments and an XML declaration.
    fn skip_misc(&mut self) -> Result<(), String> {
        loop {
            self.skip_ws();
            if self.peek("<!--") {
                let end = find(self.s, self.i + 4, b"-->").ok_or("unclosed comment")?;
                let body = &self.s[self.i + 4..end];
                if find(body, 0, b"--").is_some() {
                    return Err(format!("'--' inside a comment at byte {}", self.i));
                }
                self.i = end + 3;
            } else if self.peek("<?xml") {
                self.i = find(self.s, self.i, b"?>").ok_or("unclosed declaration")? + 2;
            } else {
                return Ok(());
            }
        }
    }

    fn name(&mut self) -> Result<String, String> {
        let start = self.i;
        while self.i < self.s.len()
            && (self.s[self.i].is_ascii_alphanumeric() || b"_-:.".contains(&self.s[self.i]))
        {
            self.i += 1;
        }
        if self.i == start {
            return Err(format!("expected a name at byte {start}"));
        }
        Ok(String::from_utf8_lossy(&self.s[start..self.i]).into_owned())
    }

    fn element(&mut self) -> Result<Element, String> {
        self.expect("<")?;
        let name = self.name()?;
        let mut attrs: Vec<(String, String)> = Vec::new();
        loop {
            self.skip_ws();
            if self.peek("/>") {
                self.i += 2;
                return Ok(Element {
                    name,
                    attrs,
                    children: vec![],
                });
            }
            if self.peek(">") {
                self.i += 1;
                break;
            }
            let key = self.name()?;
            self.skip_ws();
            self.expect("=")?;
            self.skip_ws();
            self.expect("\"")?;
            let end = find(self.s, self.i, b"\"").ok_or("unclosed attribute value")?;
            let raw = String::from_utf8_lossy(&self.s[self.i..end]).into_owned();
            if raw.contains('<') {
                return Err(format!("'<' in the value of {key}"));
            }
            self.i = end + 1;
            if attrs.iter().any(|(k, _)| *k == key) {
                return Err(format!("attribute {key} repeated in <{name}>"));
            }
            attrs.push((key, unescape(&raw)?));
        }
        let mut children = Vec::new();
        loop {
            self.skip_misc()?;
            if self.peek("</") {
                self.i += 2;
                let close = self.name()?;
                if close != name {
                    return Err(format!("</{close}> closes <{name}>"));
                }
                self.skip_ws();
                self.expect(">")?;
                return Ok(Element {
                    name,
                    attrs,
                    children,
                });
            }
            if self.i >= self.s.len() {
                return Err(format!("<{name}> is never closed"));
            }
            if !self.peek("<") {
                return Err(format!("unexpected text at byte {}", self.i));
            }
            children.push(self.element()?);
        }
    }
}

fn find(s: &[u8], from: usize, t: &[u8]) -> Option<usize> {
    (from..=s.len().saturating_sub(t.len())).find(|&k| s[k..].starts_with(t))
}

fn unescape(s: &str) -> Result<String, String> {
    let mut out = String::new();
    let mut rest = s;
    while let Some(k) = rest.find('&') {
        out.push_str(&rest[..k]);
        let end = rest[k..].find(';').ok_or("unterminated entity")? + k;
        out.push(match &rest[k + 1..end] {
            "amp" => '&',
            "lt" => '<',
            "gt" => '>',
            "quot" => '"',
            "apos" => '\'',
            e => return Err(format!("unknown entity &{e};")),
        });
        rest = &rest[end + 1..];
    }
    out.push_str(rest);
    Ok(out)
}
