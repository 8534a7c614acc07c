//! docs/problem-format.md's table of defaults states the values the library uses: every key
//! of `pvc_spec::defaults::defaults()` is documented, with the same value, and nothing else.

use std::collections::BTreeMap;

use pvc_spec::defaults::{defaults, Value};

fn documented() -> BTreeMap<String, String> {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/problem-format.md")).unwrap();
    let table = doc.split("## Defaults").nth(1).expect("a Defaults section").split("\n## ").next().unwrap();
    table
        .lines()
        .filter_map(|l| {
            let cells: Vec<&str> = l.trim().trim_matches('|').split('|').map(str::trim).collect();
            let key = cells.first()?.strip_prefix('`')?.strip_suffix('`')?;
            Some((key.to_string(), cells.get(1)?.to_string()))
        })
        .collect()
}

fn same(value: &Value, text: &str) -> bool {
    match value {
        Value::Number(x) => text.parse::<f64>().is_ok_and(|d| d == *x),
        Value::Name(n) => text == *n,
        Value::Bool(b) => text == b.to_string(),
        Value::None => text == "none",
    }
}

#[test]
fn every_default_is_documented_with_the_value_in_use() {
    let doc = documented();
    let lib = defaults();
    assert!(lib.len() > 30);
    for (key, value) in &lib {
        let text = doc.get(*key).unwrap_or_else(|| panic!("`{key}` is not in the Defaults table"));
        assert!(same(value, text), "`{key}`: documented {text}, in use {value:?}");
    }
    assert_eq!(doc.len(), lib.len(), "the table documents keys the library does not have");
}
