//! JSON documents: every document the commands write is a typed
//! `#[derive(Serialize)]` struct, turned into text here in one way
//! (pretty-printed, two-space indent) and written by capture's atomic writer.
//!
//! Field order is declaration order; documents whose keys were alphabetical
//! when they were built as `serde_json::Value` maps declare their fields in
//! that order, so their files stay byte for byte what they were.
//!
//! No document carries a non-finite number: `serde_json` would write NaN
//! and ±∞ as `null`, indistinguishable from a documented "absent" value, so
//! [`to_text`] first walks the document and refuses one, naming its path
//! (`vaf_percent.q1`). `null` appears only where a field is an `Option`.
//! The commands check their inputs so that this guard is a last line, not
//! the message a user sees for a bad record.

use std::path::Path;

use anyhow::{Context, Result};
use serde::Serialize;

/// The pretty-printed text of a document, without a trailing newline;
/// an error naming the field when a number in it is not finite.
pub fn to_text<T: Serialize + ?Sized>(doc: &T) -> Result<String> {
    let mut path = Vec::new();
    doc.serialize(finite::Check { path: &mut path })
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    serde_json::to_string_pretty(doc).context("serializing a JSON document")
}

/// Write a document to `path` atomically, its text followed by one newline.
pub fn write_json<T: Serialize + ?Sized>(path: &Path, doc: &T) -> Result<()> {
    let text = to_text(doc)? + "\n";
    rotorsid_capture::write_atomic(path, text.as_bytes())
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

/// A serializer that produces nothing and fails on the first non-finite
/// `f32`/`f64`, with the path of keys and indices that leads to it.
mod finite {
    use serde::ser::{self, Serialize};

    /// The error: the path and the value.
    #[derive(Debug)]
    pub struct NonFinite(pub String);

    impl std::fmt::Display for NonFinite {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str(&self.0)
        }
    }

    impl std::error::Error for NonFinite {}

    impl ser::Error for NonFinite {
        fn custom<T: std::fmt::Display>(msg: T) -> Self {
            NonFinite(msg.to_string())
        }
    }

    /// The checking serializer over the path so far.
    pub struct Check<'a> {
        /// Keys and indices from the document's root.
        pub path: &'a mut Vec<String>,
    }

    type R = Result<(), NonFinite>;

    impl Check<'_> {
        fn float(self, v: f64) -> R {
            if v.is_finite() {
                return Ok(());
            }
            let at = if self.path.is_empty() {
                "the document".to_string()
            } else {
                format!("`{}`", self.path.join("."))
            };
            Err(NonFinite(format!(
                "the JSON document would hold a non-finite number ({v}) at {at}; \
                 refusing to write it as null"
            )))
        }

        fn child<T: Serialize + ?Sized>(&mut self, key: String, value: &T) -> R {
            self.path.push(key);
            let r = value.serialize(Check {
                path: &mut *self.path,
            });
            self.path.pop();
            r
        }
    }

    /// A compound value: counts its elements for the path.
    pub struct Compound<'a> {
        check: Check<'a>,
        index: usize,
        key: String,
    }

    impl<'a> Compound<'a> {
        fn new(check: Check<'a>) -> Self {
            Compound {
                check,
                index: 0,
                key: String::new(),
            }
        }

        fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> R {
            let key = self.index.to_string();
            self.index += 1;
            self.check.child(key, value)
        }
    }

    macro_rules! ok {
        ($($name:ident: $t:ty),*) => {
            $(fn $name(self, _v: $t) -> R { Ok(()) })*
        };
    }

    /// The `serialize_*` methods of the compound values: each starts one.
    macro_rules! compounds {
        ($l:lifetime; $($name:ident($($arg:ident: $t:ty),*)),*) => {
            $(fn $name(self, $($arg: $t),*) -> Result<Compound<$l>, NonFinite> {
                Ok(Compound::new(self))
            })*
        };
    }

    impl<'a> ser::Serializer for Check<'a> {
        type Ok = ();
        type Error = NonFinite;
        type SerializeSeq = Compound<'a>;
        type SerializeTuple = Compound<'a>;
        type SerializeTupleStruct = Compound<'a>;
        type SerializeTupleVariant = Compound<'a>;
        type SerializeMap = Compound<'a>;
        type SerializeStruct = Compound<'a>;
        type SerializeStructVariant = Compound<'a>;

        ok!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
            serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
            serialize_u64: u64, serialize_char: char, serialize_str: &str, serialize_bytes: &[u8]);

        fn serialize_f32(self, v: f32) -> R {
            self.float(f64::from(v))
        }
        fn serialize_f64(self, v: f64) -> R {
            self.float(v)
        }
        fn serialize_none(self) -> R {
            Ok(())
        }
        fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> R {
            value.serialize(self)
        }
        fn serialize_unit(self) -> R {
            Ok(())
        }
        fn serialize_unit_struct(self, _name: &'static str) -> R {
            Ok(())
        }
        fn serialize_unit_variant(self, _n: &'static str, _i: u32, _v: &'static str) -> R {
            Ok(())
        }
        fn serialize_newtype_struct<T: Serialize + ?Sized>(
            self,
            _name: &'static str,
            value: &T,
        ) -> R {
            value.serialize(self)
        }
        fn serialize_newtype_variant<T: Serialize + ?Sized>(
            mut self,
            _name: &'static str,
            _index: u32,
            variant: &'static str,
            value: &T,
        ) -> R {
            self.child(variant.to_string(), value)
        }
        compounds!('a;
            serialize_seq(_len: Option<usize>),
            serialize_tuple(_len: usize),
            serialize_tuple_struct(_name: &'static str, _len: usize),
            serialize_tuple_variant(_name: &'static str, _index: u32, _variant: &'static str, _len: usize),
            serialize_map(_len: Option<usize>),
            serialize_struct(_name: &'static str, _len: usize),
            serialize_struct_variant(_name: &'static str, _index: u32, _variant: &'static str, _len: usize)
        );
    }

    macro_rules! elements {
        ($($tr:ident :: $method:ident),*) => {
            $(impl ser::$tr for Compound<'_> {
                type Ok = ();
                type Error = NonFinite;
                fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> R {
                    self.element(value)
                }
                fn end(self) -> R {
                    Ok(())
                }
            })*
        };
    }

    elements!(
        SerializeSeq::serialize_element,
        SerializeTuple::serialize_element,
        SerializeTupleStruct::serialize_field,
        SerializeTupleVariant::serialize_field
    );

    impl ser::SerializeMap for Compound<'_> {
        type Ok = ();
        type Error = NonFinite;
        fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> R {
            // Keys are strings or numbers in every document; their text
            // names the entry.
            self.key = serde_json::to_string(key)
                .map(|k| k.trim_matches('"').to_string())
                .unwrap_or_default();
            Ok(())
        }
        fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> R {
            let key = std::mem::take(&mut self.key);
            self.check.child(key, value)
        }
        fn end(self) -> R {
            Ok(())
        }
    }

    macro_rules! fields {
        ($($tr:ident),*) => {
            $(impl ser::$tr for Compound<'_> {
                type Ok = ();
                type Error = NonFinite;
                fn serialize_field<T: Serialize + ?Sized>(
                    &mut self,
                    key: &'static str,
                    value: &T,
                ) -> R {
                    self.check.child(key.to_string(), value)
                }
                fn end(self) -> R {
                    Ok(())
                }
            })*
        };
    }

    fields!(SerializeStruct, SerializeStructVariant);
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[derive(Serialize)]
    struct Mode {
        frequency_hz: f64,
        std_frequency_hz: Option<f64>,
    }

    #[derive(Serialize)]
    struct Doc {
        modes: Vec<Mode>,
        vaf_percent: BTreeMap<String, f64>,
    }

    fn doc(vaf: f64, f: f64) -> Doc {
        Doc {
            modes: vec![
                Mode {
                    frequency_hz: 1.0,
                    std_frequency_hz: None,
                },
                Mode {
                    frequency_hz: f,
                    std_frequency_hz: Some(0.1),
                },
            ],
            vaf_percent: BTreeMap::from([("q1".to_string(), 99.0), ("c".to_string(), vaf)]),
        }
    }

    /// A finite document is the text serde_json writes, `null` only for the
    /// absent option; ±∞ and NaN are refused with their path, wherever they
    /// sit (a map entry, a field of a list element).
    #[test]
    fn a_non_finite_number_is_refused_with_its_path_never_written_as_null() {
        let ok = doc(98.0, 2.0);
        assert_eq!(
            to_text(&ok).unwrap(),
            serde_json::to_string_pretty(&ok).unwrap()
        );
        assert_eq!(to_text(&ok).unwrap().matches("null").count(), 1);
        let e = to_text(&doc(f64::NEG_INFINITY, 2.0))
            .unwrap_err()
            .to_string();
        assert!(e.contains("(-inf) at `vaf_percent.c`"), "{e}");
        let e = to_text(&doc(98.0, f64::NAN)).unwrap_err().to_string();
        assert!(e.contains("(NaN) at `modes.1.frequency_hz`"), "{e}");
        let e = to_text(&[1.0, f64::INFINITY]).unwrap_err().to_string();
        assert!(e.contains("(inf) at `1`"), "{e}");
    }
}
