//! The sky's editors: the `[environment]` table (added, removed, its image picked by a
//! dialog, its intensity and rotation) and a sun's direction as two angles, elevation above
//! the horizon and azimuth about +y, which is how a user thinks of where the sun stands.

use super::params_editor::params_editor;
use crate::core::describe::Value;
use crate::core::scene::SceneDoc;
use crate::core::scene::doc::EnvironmentDoc;
use crate::core::scene::doc::environment::ENVIRONMENT;
use glam::Vec3;

/// The environment's editor; returns the key of a file parameter whose picker was asked for.
pub fn environment_editor(ui: &mut egui::Ui, doc: &mut SceneDoc) -> Option<&'static str> {
    let Some(env) = &mut doc.environment else {
        ui.label("No environment: rays that leave the scene find the background.");
        if ui.button("Add environment").clicked() {
            // A background becomes the environment's colour (the same light, one table);
            // with none, the sky starts white, of radiance 1.
            let mut env = EnvironmentDoc::default();
            let background = std::mem::take(&mut doc.render.background);
            if background != [0.0; 3] {
                env.params.set("color", Value::Triple(background));
            }
            doc.environment = Some(env);
        }
        return None;
    };
    let pick = params_editor(ui, ENVIRONMENT, &mut env.params).map(|p| p.0);
    if ui.button("Remove environment").clicked() {
        // A constant sky goes back to the background it may have come from.
        if env.image().is_none() && env.params.is_set("color") {
            doc.render.background = env.color().map(|x| x * env.intensity());
        }
        doc.environment = None;
    }
    pick
}

/// Elevation and azimuth (degrees) of the sun whose light travels along `direction`: the
/// sun stands at -direction, elevation above the xz plane, azimuth from -z towards +x.
pub fn sun_angles(direction: [f32; 3]) -> (f32, f32) {
    let towards = -Vec3::from(direction).normalize_or_zero();
    let elevation = towards.y.clamp(-1.0, 1.0).asin().to_degrees();
    let azimuth = towards.x.atan2(-towards.z).to_degrees();
    (elevation, azimuth)
}

/// The direction the light of a sun at `elevation` and `azimuth` (degrees) travels.
pub fn sun_direction(elevation: f32, azimuth: f32) -> [f32; 3] {
    let (e, a) = (elevation.to_radians(), azimuth.to_radians());
    let towards = Vec3::new(e.cos() * a.sin(), e.sin(), -e.cos() * a.cos());
    (-towards).to_array()
}

/// Two sliders for the direction of a directional light's `direction` parameter.
pub fn sun_angles_editor(ui: &mut egui::Ui, params: &mut crate::core::describe::Params) {
    let Some(Value::Triple(d)) = params.get("direction").cloned() else {
        return;
    };
    let (mut elevation, mut azimuth) = sun_angles(d);
    let e = ui.add(egui::Slider::new(&mut elevation, -90.0..=90.0).text("Sun elevation"));
    let a = ui.add(egui::Slider::new(&mut azimuth, -180.0..=180.0).text("Sun azimuth"));
    if e.changed() || a.changed() {
        params.set("direction", Value::Triple(sun_direction(elevation, azimuth)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The angles and the direction invert each other, and a sun straight up shines down.
    #[test]
    fn sun_angles_and_direction_invert_each_other() {
        for (e, a) in [(30.0, 0.0), (45.0, 90.0), (10.0, -135.0), (80.0, 170.0)] {
            let (e2, a2) = sun_angles(sun_direction(e, a));
            assert!((e2 - e).abs() < 1e-3 && (a2 - a).abs() < 1e-3, "({e}, {a}) -> ({e2}, {a2})");
        }
        let down = sun_direction(90.0, 0.0);
        assert!((Vec3::from(down) - Vec3::NEG_Y).length() < 1e-6, "{down:?}");
    }
}
