//! The parsed TOML document of an input file, with the spans of its values: the line an
//! error names is the line of the value in error (the second `[[task]]`'s `period`, not the
//! first `period =` of the file), and every number of the file is checked to be finite and
//! in range ([`MAX_NUMBER`]) before it reaches a computation.

use super::limits::MAX_NUMBER;
use super::FileError;
use std::ops::Range;
use std::path::Path;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// A TOML text and, when it parses, its spanned document.
pub(crate) struct Document<'a> {
    text: &'a str,
    root: Option<Spanned<DeTable<'a>>>,
}

/// One step of a field path: a key of a table or an index of an array.
#[derive(Debug, Clone, PartialEq)]
enum Step<'f> {
    Key(&'f str),
    Index(usize),
}

/// The steps of a field as errors name it (`task[1] (`b`).wrench`, `finger[0].joint[2].axis`):
/// keys separated by `.`, indices in brackets; a name in ``(`...`)`` is dropped.
fn steps(field: &str) -> Vec<Step<'_>> {
    let mut out = Vec::new();
    let mut rest = field;
    while !rest.is_empty() {
        if let Some(r) = rest.strip_prefix(" (`") {
            // A name for the reader: skip to its closing "`)".
            rest = r.find("`)").map_or("", |end| &r[end + 2..]);
        } else if let Some(r) = rest.strip_prefix('.') {
            rest = r;
        } else if let Some(r) = rest.strip_prefix('[') {
            let end = r.find(']').unwrap_or(r.len());
            match r[..end].parse() {
                Ok(i) => out.push(Step::Index(i)),
                Err(_) => return out,
            }
            rest = r.get(end + 1..).unwrap_or("");
        } else {
            let end = rest.find(['.', '[', ' ']).unwrap_or(rest.len());
            if end == 0 {
                return out;
            }
            out.push(Step::Key(&rest[..end]));
            rest = &rest[end..];
        }
    }
    out
}

impl<'a> Document<'a> {
    /// Parses `text` (a text that does not parse has no spans: its errors come from the
    /// deserialiser, with their own line).
    pub fn parse(text: &'a str) -> Self {
        Document {
            text,
            root: DeTable::parse(text).ok(),
        }
    }

    /// The 1-based line of byte offset `at`.
    fn line_at(&self, at: usize) -> usize {
        self.text[..at.min(self.text.len())].matches('\n').count() + 1
    }

    /// The span of the deepest value on the way to `field` (the value itself when it is in
    /// the file; the table that lacks it otherwise). `None` when not even the first step is
    /// in the file.
    fn span_of(&self, field: &str) -> Option<Range<usize>> {
        let root = self.root.as_ref()?;
        let mut found: Option<Range<usize>> = None;
        let mut table: Option<&DeTable<'a>> = Some(root.get_ref());
        let mut array: Option<&[Spanned<DeValue<'a>>]> = None;
        for step in steps(field) {
            let next: Option<&Spanned<DeValue<'a>>> = match (step, table, array) {
                (Step::Key(k), Some(t), _) => t
                    .iter()
                    .find(|(key, _)| key.get_ref().as_ref() == k)
                    .map(|(_, v)| v),
                (Step::Index(i), _, Some(a)) => a.get(i),
                _ => None,
            };
            let Some(v) = next else { break };
            found = Some(v.span());
            table = None;
            array = None;
            match v.get_ref() {
                DeValue::Table(t) => table = Some(t),
                DeValue::Array(a) => array = Some(a.as_ref()),
                _ => {}
            }
        }
        found
    }

    /// The 1-based line of `field` (see [`Self::span_of`]).
    pub fn line_of(&self, field: &str) -> Option<usize> {
        self.span_of(field).map(|s| self.line_at(s.start))
    }

    /// `err` with the line of its field, when it is about this file (`path`) and names a
    /// field found in it; other errors unchanged.
    pub fn locate(&self, path: &Path, mut err: FileError) -> FileError {
        if err.path == path {
            if let Some(line) = err.field.as_deref().and_then(|f| self.line_of(f)) {
                err.line = Some(line);
            }
        }
        err
    }

    /// Checks that every number of the file is finite and at most [`MAX_NUMBER`] in
    /// magnitude; the error names the first other number, its field and its line.
    pub fn check_numbers(&self, path: &Path) -> Result<(), FileError> {
        let Some(root) = &self.root else {
            return Ok(());
        };
        let mut field = String::new();
        self.check_table(path, root.get_ref(), &mut field)
    }

    fn check_table(
        &self,
        path: &Path,
        table: &DeTable<'a>,
        field: &mut String,
    ) -> Result<(), FileError> {
        for (key, value) in table.iter() {
            let len = field.len();
            if !field.is_empty() {
                field.push('.');
            }
            field.push_str(key.get_ref());
            self.check_value(path, value, field)?;
            field.truncate(len);
        }
        Ok(())
    }

    fn check_value(
        &self,
        path: &Path,
        value: &Spanned<DeValue<'a>>,
        field: &mut String,
    ) -> Result<(), FileError> {
        let bad = |shown: &str| {
            let mut e = FileError::field(
                path,
                field.clone(),
                format!(
                    "{shown} is out of range: every number in an input file must be finite \
                     and at most {MAX_NUMBER:e} in magnitude"
                ),
            );
            e.line = Some(self.line_at(value.span().start));
            e
        };
        match value.get_ref() {
            DeValue::Float(f) => {
                let v: f64 = f.as_str().parse().unwrap_or(f64::NAN);
                if !(v.is_finite() && v.abs() <= MAX_NUMBER) {
                    return Err(bad(f.as_str()));
                }
            }
            DeValue::Integer(i) => {
                let ok = i128::from_str_radix(i.as_str(), i.radix())
                    .is_ok_and(|v| v.unsigned_abs() as f64 <= MAX_NUMBER);
                if !ok {
                    return Err(bad(&i.to_string()));
                }
            }
            DeValue::Array(a) => {
                for (k, v) in a.iter().enumerate() {
                    let len = field.len();
                    field.push_str(&format!("[{k}]"));
                    self.check_value(path, v, field)?;
                    field.truncate(len);
                }
            }
            DeValue::Table(t) => self.check_table(path, t, field)?,
            DeValue::String(_) | DeValue::Boolean(_) | DeValue::Datetime(_) => {}
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_steps_drop_names_and_read_indices() {
        assert_eq!(
            steps("task[1] (`a.b`).wrench[2]"),
            vec![
                Step::Key("task"),
                Step::Index(1),
                Step::Key("wrench"),
                Step::Index(2)
            ]
        );
        assert_eq!(
            steps("finger[0].joint[2].axis"),
            vec![
                Step::Key("finger"),
                Step::Index(0),
                Step::Key("joint"),
                Step::Index(2),
                Step::Key("axis")
            ]
        );
    }

    #[test]
    fn the_line_is_the_one_of_the_value_in_the_named_element() {
        let text = "[[task]]\nname = \"a\"\nperiod = 1\n\n[[task]]\nname = \"b\"\nperiod = 2\n";
        let doc = Document::parse(text);
        assert_eq!(doc.line_of("task[1].period"), Some(7));
        assert_eq!(doc.line_of("task[0].period"), Some(3));
        // A key that is missing: the line of the table that lacks it.
        assert_eq!(
            doc.line_of("task[1] (`b`).samples").map(|l| l >= 5),
            Some(true)
        );
        assert_eq!(doc.line_of("nothing"), None);
    }

    #[test]
    fn numbers_out_of_range_are_named_with_field_and_line() {
        let text = "a = 1\n[b]\nc = [1.0, 2.0, nan]\n";
        let err = Document::parse(text)
            .check_numbers(Path::new("f.toml"))
            .unwrap_err();
        assert_eq!(err.field.as_deref(), Some("b.c[2]"));
        assert_eq!(err.line, Some(3));
        for bad in [
            "x = 1e308",
            "x = -inf",
            "x = 9223372036854775807",
            "x = 2e9",
        ] {
            assert!(Document::parse(bad)
                .check_numbers(Path::new("f.toml"))
                .is_err());
        }
        assert!(Document::parse("x = -1e9\ny = 0x10")
            .check_numbers(Path::new("f.toml"))
            .is_ok());
    }
}
