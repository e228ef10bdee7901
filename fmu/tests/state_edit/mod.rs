//! Edits of a serialized FMU state (MessagePack) for the corrupted-state tests: decode,
//! find a value by its path, edit it, encode again.

use rmpv::Value;

/// The state's MessagePack value.
pub fn decode(bytes: &[u8]) -> Value {
    rmpv::decode::read_value(&mut &bytes[..]).expect("MessagePack")
}

/// The value's MessagePack bytes.
pub fn encode(v: &Value) -> Vec<u8> {
    let mut out = Vec::new();
    rmpv::encode::write_value(&mut out, v).unwrap();
    out
}

/// The value at `path` (map keys, or indices of arrays).
pub fn at<'a>(v: &'a mut Value, path: &str) -> &'a mut Value {
    path.split('.').fold(v, |v, key| match v {
        Value::Map(entries) => entries
            .iter_mut()
            .find(|(k, _)| k.as_str() == Some(key))
            .map(|(_, x)| x)
            .unwrap_or_else(|| panic!("no key {key} in {path}")),
        Value::Array(xs) => &mut xs[key.parse::<usize>().expect("an index")],
        other => panic!("{key} of {path}: not a map or array: {other}"),
    })
}

/// The bytes with `edit` applied at `path`.
pub fn corrupt(bytes: &[u8], path: &str, edit: impl FnOnce(&mut Value)) -> Vec<u8> {
    let mut v = decode(bytes);
    edit(at(&mut v, path));
    encode(&v)
}

/// Drops a list's last element.
pub fn shorten(v: &mut Value) {
    match v {
        Value::Array(xs) => {
            xs.pop().expect("a non-empty list");
        }
        other => panic!("not a list: {other}"),
    }
}
