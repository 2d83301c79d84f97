//! Reading a `SCENE.toml` (the format of `scenes/*.toml`: `[arm] links = [..]` and any number of
//! `[[obstacles]] center = [x, y]  radius = r`) into link lengths and circles `[x, y, r]`.
//!
//! Used by the host runner and, through `#[path]`, by the build script that bakes the seed scene
//! into the image, so both read a file the same way: numbers as `f64`, rounded once to `f32`, as
//! the trainer reads them. Ranges (positive finite links and radii) are the core's to check
//! (`Arm::new`, `Scene::new`), so its messages name the offending link or obstacle.

use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    arm: ArmSpec,
    #[serde(default)]
    obstacles: Vec<Obstacle>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ArmSpec {
    links: Vec<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Obstacle {
    center: [f64; 2],
    radius: f64,
}

/// Parses scene text; errors are one line that starts with `name` and says where the problem is.
pub fn parse(text: &str, name: &str) -> Result<(Vec<f32>, Vec<[f32; 3]>), String> {
    let file: File = toml::from_str(text).map_err(|e| {
        let line = e
            .span()
            .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
        let what = e.message().replace('\n', " ");
        match line {
            Some(l) => format!("{name}: line {l}: {what}"),
            None => format!("{name}: {what}"),
        }
    })?;
    let links = file.arm.links.iter().map(|&l| l as f32).collect();
    let circles = file
        .obstacles
        .iter()
        .map(|o| [o.center[0] as f32, o.center[1] as f32, o.radius as f32])
        .collect();
    Ok((links, circles))
}
