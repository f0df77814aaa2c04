//! A config read leniently: a struct `C`'s keys, read and checked as `C` reads them (its
//! `deny_unknown_fields` included), and every other key set aside, for a warning.
//!
//! Not `#[serde(flatten)]` of `C` beside an ignored-keys map: flatten buffers the keys
//! and hands them to `C` later, so an error no longer names its key (`config: …` instead
//! of `config.frames: …`), and `C`'s `deny_unknown_fields` refuses the buffer. Here `C`
//! reads the JSON object itself, through a view that skips the keys it does not know.

use serde::Deserialize;
use serde::de::{DeserializeSeed, Deserializer, IgnoredAny, MapAccess, Visitor};
use std::collections::BTreeSet;
use std::fmt;

/// `C` from `d`, and the keys that are not `C`'s (sorted). `expecting` names the config in
/// errors about what is no map at all (`struct LidarFileConfig`), as serde's derive would.
pub fn deserialize<'de, C: Deserialize<'de>, D: Deserializer<'de>>(
    d: D,
    expecting: &'static str,
) -> Result<(C, BTreeSet<String>), D::Error> {
    let mut ignored = BTreeSet::new();
    let config = C::deserialize(Outer {
        d,
        expecting,
        ignored: &mut ignored,
    })?;
    Ok((config, ignored))
}

/// The deserializer as `C` gets it: unchanged but for `deserialize_struct`, where serde's
/// derive names `C`'s fields, so that the object's other keys can be skipped.
struct Outer<'i, D> {
    d: D,
    expecting: &'static str,
    ignored: &'i mut BTreeSet<String>,
}

impl<'de, D: Deserializer<'de>> Deserializer<'de> for Outer<'_, D> {
    type Error = D::Error;
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, D::Error> {
        let filter = Filter {
            visitor,
            expecting: self.expecting,
            fields,
            ignored: self.ignored,
        };
        self.d.deserialize_struct(name, fields, filter)
    }
    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, D::Error> {
        self.d.deserialize_any(visitor)
    }
    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes
        byte_buf option unit unit_struct newtype_struct seq tuple tuple_struct map enum
        identifier ignored_any
    }
}

/// `C`'s visitor, handed a map that holds only `C`'s keys. Nothing else is a config (a
/// sequence neither, which serde's derive would take as `C`'s fields in order).
struct Filter<'i, V> {
    visitor: V,
    expecting: &'static str,
    fields: &'static [&'static str],
    ignored: &'i mut BTreeSet<String>,
}

impl<'de, V: Visitor<'de>> Visitor<'de> for Filter<'_, V> {
    type Value = V::Value;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.expecting)
    }
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<V::Value, A::Error> {
        self.visitor.visit_map(Skipping {
            map,
            fields: self.fields,
            ignored: self.ignored,
        })
    }
}

struct Skipping<'i, A> {
    map: A,
    fields: &'static [&'static str],
    ignored: &'i mut BTreeSet<String>,
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for Skipping<'_, A> {
    type Error = A::Error;
    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        while let Some(key) = self.map.next_key::<String>()? {
            if self.fields.contains(&key.as_str()) {
                let key = serde::de::value::StringDeserializer::<A::Error>::new(key);
                return seed.deserialize(key).map(Some);
            }
            self.map.next_value::<IgnoredAny>()?;
            self.ignored.insert(key);
        }
        Ok(None)
    }
    fn next_value_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<T::Value, A::Error> {
        self.map.next_value_seed(seed)
    }
}
