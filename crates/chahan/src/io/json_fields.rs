//! The JSON field types that recordings and scenes are read through: serde derives over these
//! give every refusal the field's path (`ingredients[0].at`) and the house message (`must be
//! a number`), where serde alone would say `invalid type: string "0", expected f64`.
//!
//! Each type here reads one kind of JSON value and refuses any other with one fixed message,
//! whatever serde's own error was. [`Object`] and [`List`] also let the errors of what they
//! hold through untouched, so the innermost field is named. [`read`] runs a derive over a
//! parsed [`Value`] and returns the path and message of the first refusal.
//!
//! Structs read through [`Object`] are `#[serde(deny_unknown_fields)]`; serde's message for
//! an unknown field is reworded to list the struct's fields (which the derive hands to
//! `deserialize_struct`) in the house style.

use core::cell::Cell;
use core::fmt;
use core::marker::PhantomData;

use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::Value;

/// A field that could not be read: its path (`p`, `heat.burner[0]`, `ingredients[2].name`)
/// and what is wrong with it (`must be a number`, `is unknown (expected one of …)`).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FieldError {
    pub path: String,
    pub message: String,
}

/// Reads `T` from `value` (an object: callers refuse other JSON first, with their own
/// message), naming the first field it refuses.
pub(crate) fn read<'a, T: Deserialize<'a>>(value: &'a Value) -> Result<T, FieldError> {
    serde_path_to_error::deserialize::<_, Object<T>>(value)
        .map(|object| object.0)
        .map_err(|e| FieldError {
            path: e.path().to_string(),
            message: e.into_inner().to_string(),
        })
}

/// For an optional field (`#[serde(default, deserialize_with = "present")]`): absent is
/// `None`, and `null` is read as `T` (and refused as such), not taken for absent as serde's
/// `Option` would.
pub(crate) fn present<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    deserializer: D,
) -> Result<Option<T>, D::Error> {
    T::deserialize(deserializer).map(Some)
}

/// Reads `T`, replacing whatever error it gives with `message`. Only for values that hold no
/// fields of their own: their errors' paths would be lost.
fn leaf<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    deserializer: D,
    message: impl fmt::Display,
) -> Result<T, D::Error> {
    T::deserialize(deserializer).map_err(|_| de::Error::custom(message))
}

/// A finite JSON number.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Number(pub f64);

impl<'de> Deserialize<'de> for Number {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        const MESSAGE: &str = "must be a number";
        // serde_json yields no NaN or infinity; the test keeps the type's promise total anyway.
        let x: f64 = leaf(deserializer, MESSAGE)?;
        if x.is_finite() {
            Ok(Number(x))
        } else {
            Err(de::Error::custom(MESSAGE))
        }
    }
}

/// A JSON string.
#[derive(Clone, Debug)]
pub(crate) struct Text(pub String);

impl<'de> Deserialize<'de> for Text {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        leaf(deserializer, "must be a string").map(Text)
    }
}

/// A JSON number that is a whole number from 0 to `u64::MAX` (`1.0` is not).
#[derive(Clone, Copy, Debug)]
pub(crate) struct WholeNumber(pub u64);

impl<'de> Deserialize<'de> for WholeNumber {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        leaf(deserializer, "must be a whole number ≥ 0").map(WholeNumber)
    }
}

/// A JSON array of exactly `N` finite numbers, or `message`.
pub(crate) fn numbers<'de, D: Deserializer<'de>, const N: usize>(
    deserializer: D,
    message: impl fmt::Display,
) -> Result<[f64; N], D::Error> {
    // Read as a whole value first: serde would name the bad element (`p[1]`), and the message
    // is about the array.
    let value: Value = Deserialize::deserialize(deserializer)?;
    let items: Vec<f64> =
        Deserialize::deserialize(&value).map_err(|_| de::Error::custom(&message))?;
    <[f64; N]>::try_from(items)
        .ok()
        .filter(|a| a.iter().all(|x| x.is_finite()))
        .ok_or_else(|| de::Error::custom(message))
}

/// A JSON array of `N` numbers, refused as `must be an array of N numbers`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Numbers<const N: usize>(pub [f64; N]);

impl<'de, const N: usize> Deserialize<'de> for Numbers<N> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        numbers(
            deserializer,
            format_args!("must be an array of {N} numbers"),
        )
        .map(Numbers)
    }
}

/// `T` read from a JSON object, and only from one: serde's derive would also read a struct
/// from an array, field by field.
#[derive(Clone, Debug)]
pub(crate) struct Object<T>(pub T);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Object<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let entered = Cell::new(false);
        deserializer
            .deserialize_any(ObjectVisitor {
                entered: &entered,
                target: PhantomData,
            })
            .map(Object)
            // Before `visit_map` the value was not an object; after it, the error is a field's.
            .map_err(|e| match entered.get() {
                true => e,
                false => de::Error::custom("must be a JSON object"),
            })
    }
}

struct ObjectVisitor<'a, T> {
    entered: &'a Cell<bool>,
    target: PhantomData<T>,
}

impl<'de, T: Deserialize<'de>> Visitor<'de> for ObjectVisitor<'_, T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON object")
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
        self.entered.set(true);
        let fields = Cell::new(&[][..]);
        T::deserialize(StructOf {
            map,
            fields: &fields,
        })
        .map_err(|e| {
            // `deny_unknown_fields` refused a key of this object (its path ends in the key);
            // a nested object's refusal was reworded where it happened.
            if e.to_string().starts_with("unknown field `") {
                let expected = fields.get().join(", ");
                de::Error::custom(format_args!("is unknown (expected one of {expected})"))
            } else {
                e
            }
        })
    }
}

/// A map handed to a derive, remembering the field names the derive asks for.
struct StructOf<'a, A> {
    map: A,
    fields: &'a Cell<&'static [&'static str]>,
}

impl<'de, A: MapAccess<'de>> Deserializer<'de> for StructOf<'_, A> {
    type Error = A::Error;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, A::Error> {
        visitor.visit_map(self.map)
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, A::Error> {
        self.fields.set(fields);
        visitor.visit_map(self.map)
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier
        ignored_any
    }
}

/// A JSON array of `T`, each element's errors named by its index (`burner[2]`).
#[derive(Clone, Debug)]
pub(crate) struct List<T>(pub Vec<T>);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for List<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let entered = Cell::new(false);
        deserializer
            .deserialize_any(ListVisitor {
                entered: &entered,
                element: PhantomData,
            })
            .map(List)
            .map_err(|e| match entered.get() {
                true => e,
                false => de::Error::custom("must be a JSON array"),
            })
    }
}

struct ListVisitor<'a, T> {
    entered: &'a Cell<bool>,
    element: PhantomData<T>,
}

impl<'de, T: Deserialize<'de>> Visitor<'de> for ListVisitor<'_, T> {
    type Value = Vec<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON array")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
        self.entered.set(true);
        let mut items = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1024));
        while let Some(item) = seq.next_element_seed(PhantomData::<T>)? {
            items.push(item);
        }
        Ok(items)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Inner {
        #[serde(default, deserialize_with = "present")]
        x: Option<Number>,
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Outer {
        #[serde(default, deserialize_with = "present")]
        name: Option<Text>,
        #[serde(default, deserialize_with = "present")]
        seed: Option<WholeNumber>,
        #[serde(default, deserialize_with = "present")]
        p: Option<Numbers<3>>,
        #[serde(default, deserialize_with = "present")]
        inner: Option<Object<Inner>>,
        #[serde(default, deserialize_with = "present")]
        list: Option<List<Object<Inner>>>,
    }

    fn refusal(json: &str) -> (String, String) {
        let value: Value = serde_json::from_str(json).unwrap();
        let e = read::<Outer>(&value).expect_err(json);
        (e.path, e.message)
    }

    #[test]
    fn each_refusal_names_the_innermost_field_and_says_what_it_must_be() {
        for (json, path, message) in [
            (r#"{"name":5}"#, "name", "must be a string"),
            (r#"{"name":null}"#, "name", "must be a string"),
            (r#"{"seed":1.0}"#, "seed", "must be a whole number ≥ 0"),
            (r#"{"seed":-1}"#, "seed", "must be a whole number ≥ 0"),
            (r#"{"p":[0,"1",2]}"#, "p", "must be an array of 3 numbers"),
            (r#"{"p":[0,1]}"#, "p", "must be an array of 3 numbers"),
            (r#"{"inner":[1]}"#, "inner", "must be a JSON object"),
            (r#"{"inner":{"x":"1"}}"#, "inner.x", "must be a number"),
            (r#"{"list":{}}"#, "list", "must be a JSON array"),
            (r#"{"list":[{},5]}"#, "list[1]", "must be a JSON object"),
            (r#"{"list":[{},{"x":[]}]}"#, "list[1].x", "must be a number"),
            (
                r#"{"colour":1}"#,
                "colour",
                "is unknown (expected one of name, seed, p, inner, list)",
            ),
            (
                r#"{"list":[{"y":1}]}"#,
                "list[0].y",
                "is unknown (expected one of x)",
            ),
        ] {
            assert_eq!(refusal(json), (path.into(), message.into()), "{json}");
        }
    }

    #[test]
    fn absent_fields_are_none_and_present_ones_are_read_exactly() {
        let value: Value = serde_json::from_str(
            r#"{"p":[0.1,-0,1e-300],"list":[{"x":3}],"seed":18446744073709551615}"#,
        )
        .unwrap();
        let o = read::<Outer>(&value).unwrap();
        assert!(o.name.is_none() && o.inner.is_none());
        let p = o.p.unwrap().0;
        assert_eq!(p.map(f64::to_bits), [0.1, -0.0, 1e-300].map(f64::to_bits));
        assert_eq!(o.seed.unwrap().0, u64::MAX);
        assert_eq!(o.list.unwrap().0[0].0.x.unwrap().0, 3.0);
    }
}
