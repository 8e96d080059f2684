//! The checks of exercises 2 and 6: Phong's light from one lamp, and the mirror's direction.

use super::{check, near, show, Cases, Check, PhongFn, ReflectFn};
use crate::render::material::Phong;
use glam::Vec3;

/// Exercise 2: nothing from behind, Lambert's cosine, Phong's white highlight, no NaN.
pub fn phong_checks(f: PhongFn) -> Vec<Check> {
    let m = Phong::GLAZED;
    let matte = Phong { specular: 0.0, ..m };
    let shiny = Phong { diffuse: 0.0, ..m };
    let n = Vec3::Y;
    let tilted = |deg: f32| Vec3::new(deg.to_radians().sin(), deg.to_radians().cos(), 0.0);
    vec![
        check("gives no light from below the horizon", || {
            let got = f(n, Vec3::new(0.3, -0.9, 0.1).normalize(), n, &m);
            match got {
                g if g == Vec3::ZERO => Ok(()),
                g if g.min_element() < 0.0 => Err(format!(
                    "{}: a light below the surface (n · l < 0) takes light away; give nothing \
                     where n · l ≤ 0",
                    show(g)
                )),
                g => Err(format!(
                    "{}: a light behind the surface still lights it; where n · l ≤ 0 the lamp \
                     adds nothing (check the sign, not the size, of n · l)",
                    show(g)
                )),
            }
        }),
        check("dims the diffuse light by the cosine (Lambert)", || {
            for deg in [0.0, 30.0, 60.0, 80.0] {
                let l = tilted(deg);
                let got = f(n, l, tilted(-70.0), &matte);
                let want = matte.diffuse * n.dot(l) * matte.color;
                if !near(got, want, 1e-3) {
                    return Err(if near(got, matte.diffuse * matte.color, 1e-3) {
                        "the surface is as bright at a grazing light as under a light straight \
                         above: the diffuse term falls with the cosine between the normal and \
                         the light, n · l (chapter 2)"
                            .to_owned()
                    } else if near(got, n.dot(l) * matte.color, 1e-3) {
                        "the diffuse term is not weighed by material.diffuse".to_owned()
                    } else {
                        format!(
                            "with the light {deg}° from the normal and no highlight: expected \
                             diffuse × cos × colour = {}, got {}",
                            show(want),
                            show(got)
                        )
                    });
                }
            }
            Ok(())
        }),
        check(
            "puts Phong's white highlight around the light's mirror direction",
            || {
                let l = tilted(40.0);
                let mirror = 2.0 * n.dot(l) * n - l;
                for off in [0.0f32, 4.0, 9.0] {
                    let e = tilted(-40.0 + off);
                    let got = f(n, l, e, &shiny);
                    let want =
                        Vec3::splat(shiny.specular * mirror.dot(e).max(0.0).powf(m.shininess));
                    if !near(got, want, 1e-3) {
                        let half = (l + e).normalize();
                        let blinn = shiny.specular * n.dot(half).powf(m.shininess);
                        return Err(if near(got, Vec3::splat(blinn), 1e-3) {
                            "that is Blinn's half-vector highlight; this tracer, like the tutorial, \
                         uses Phong's: the light's mirror direction r = 2 (n · l) n − l \
                         against the eye, (r · e)^shininess"
                            .to_owned()
                        } else if near(got, want * m.color, 1e-3) {
                            "the highlight is tinted: it is white, specular × (r · e)^shininess \
                         on every channel, not times the colour"
                                .to_owned()
                        } else {
                            format!(
                            "with the eye {off}° off the mirror direction and no diffuse term: \
                             expected {}, got {}",
                            show(want),
                            show(got)
                        )
                        });
                    }
                }
                Ok(())
            },
        ),
        check(
            "gives no highlight, and no NaN, when the eye faces away from it",
            || {
                // A fractional exponent: a negative r · e to its power is NaN, not a small number.
                let fractional = Phong {
                    shininess: 7.5,
                    ..shiny
                };
                let got = f(n, tilted(40.0), tilted(60.0), &fractional);
                match got.is_finite() && got.length() < 1e-6 {
                    true => Ok(()),
                    false => Err(format!(
                        "{}: where r · e < 0 the highlight is 0; clamp r · e to 0 before powf (a \
                     negative base to a fractional power is NaN)",
                        show(got)
                    )),
                }
            },
        ),
    ]
}

/// Exercise 6: off a floor, off a tilted surface, same length, away from the surface.
pub fn reflect_checks(f: ReflectFn) -> Vec<Check> {
    let mut cases = Cases::new(11);
    let pairs: Vec<(Vec3, Vec3)> = (0..48)
        .map(|_| {
            let n = cases.direction();
            let d = cases.direction();
            (if d.dot(n) > 0.0 { -d } else { d }, n)
        })
        .collect();
    let want = |d: Vec3, n: Vec3| d - 2.0 * d.dot(n) * n;
    vec![
        check("mirrors a ray off a floor", || {
            let d = Vec3::new(1.0, -1.0, 0.0).normalize();
            let got = f(d, Vec3::Y);
            let expected = Vec3::new(1.0, 1.0, 0.0).normalize();
            match near(got, expected, 1e-4) {
                true => Ok(()),
                false if near(got, -expected, 1e-4) => Err(
                    "it points back where the ray came from: reflect(d, n) is where the ray \
                     goes next, d − 2 (d · n) n"
                        .to_owned(),
                ),
                false => Err(format!(
                    "a ray going down at 45° onto a floor (normal +y) should leave at {}, \
                     got {}",
                    show(expected),
                    show(got)
                )),
            }
        }),
        check("keeps the ray's length", || {
            for &(d, n) in &pairs {
                let length = f(d, n).length();
                if (length - 1.0).abs() > 1e-4 {
                    return Err(format!(
                        "a unit ray comes out of length {length:.4}: d − (d · n) n is only the \
                         part along the surface; the mirror takes the normal part away twice, \
                         d − 2 (d · n) n"
                    ));
                }
            }
            Ok(())
        }),
        check("leaves the surface on the ray's side", || {
            match pairs.iter().find(|(d, n)| f(*d, *n).dot(*n) <= 0.0) {
                None => Ok(()),
                Some(_) => Err(
                    "it goes into the surface: the normal part of d changes sign, \
                                so the term is − 2 (d · n) n, with a minus"
                        .to_owned(),
                ),
            }
        }),
        check("mirrors about any normal, not just the floor's", || {
            for &(d, n) in &pairs {
                let got = f(d, n);
                if !near(got, want(d, n), 1e-4) {
                    return Err(format!(
                        "for d = {} and n = {} expected {}, got {}: flip the part of d along \
                         n, not one coordinate",
                        show(d),
                        show(n),
                        show(want(d, n)),
                        show(got)
                    ));
                }
            }
            Ok(())
        }),
    ]
}
