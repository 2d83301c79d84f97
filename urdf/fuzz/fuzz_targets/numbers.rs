//! The importer's numbers: any text as `--tool` and `--package`, and spliced into a URDF's
//! origins, axes, limits, sizes and scale, imported from base to tip. Nothing may panic; every
//! refusal is an error value.
#![no_main]

use armflow_urdf::{Options, import_text, numbers};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

const ROBOT: &str = r#"<robot name="fuzz">
  <link name="base"><collision><origin xyz="{0}" rpy="{1}"/><geometry><box size="{2}"/></geometry></collision></link>
  <link name="upper"><collision><geometry><cylinder radius="{3}" length="{4}"/></geometry></collision></link>
  <link name="fore"><collision><geometry><sphere radius="{5}"/></geometry></collision></link>
  <link name="tip"/>
  <joint name="a" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="{6}" rpy="{7}"/><axis xyz="{8}"/><limit lower="{9}" upper="{10}" effort="1" velocity="1"/></joint>
  <joint name="b" type="continuous"><parent link="upper"/><child link="fore"/>
    <origin xyz="0 0 0.3"/><axis xyz="{11}"/></joint>
  <joint name="c" type="fixed"><parent link="fore"/><child link="tip"/><origin xyz="{12}" rpy="{13}"/></joint>
</robot>"#;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = numbers::point(&text);
    let _ = numbers::package(&text);
    // Fourteen fields, separated by `|`; missing ones are a sane default.
    let defaults = [
        "0 0 0", "0 0 0", "0.1 0.1 0.1", "0.05", "0.3", "0.05", "0 0 0.1", "0 0 0", "0 0 1", "-1",
        "1", "0 1 0", "0 0 0.1", "0 0 0",
    ];
    let fields: Vec<&str> = text.split('|').collect();
    let mut urdf = ROBOT.to_string();
    for (k, d) in defaults.iter().enumerate() {
        let value = fields.get(k).copied().unwrap_or(d);
        // Keep the XML well formed: the attribute's quotes and tags are not under test.
        let value: String = value.chars().filter(|c| !matches!(c, '"' | '<' | '>' | '&')).collect();
        urdf = urdf.replace(&format!("{{{k}}}"), &value);
    }
    let _ = import_text(&urdf, &Options::new(Path::new("fuzz.urdf"), "base", "tip"));
});
