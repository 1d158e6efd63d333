//! A measurement, not product code, kept for reproduction (docs/measurements.md, "Margin
//! images"): the held-out queries of `tests/arm_images.rs`, each margin answer's PSNR split
//! into shape and texture (true shape with the synthesized texture weights, synthesized shape
//! with the true texture), the other sets that cover it, and alternative shapes (a global
//! network, a set network with nearby examples added, piecewise-linear interpolation).
//! `KERNEL=tps|cubic` learns with another kernel. Rows are printed as `ROW`, `ALT`, `NEAR`,
//! `VAR` and `ALLQ` lines.
//!
//! Run at 24b0d89: copy to `tests/psnr_diag.rs`, then `cargo test --release --test psnr_diag
//! -- --ignored --nocapture`.

use armsim::{ImageMode, Preset, Scene, WalkSpec};
use exsets_core::{
    ImageModel, ImageOptions, ImageSynthesis, LearnParams, learn_trajectory,
    rbf::{Kernel, RbfParams, Tail},
    warp::{BlendWarper, CanonicalTexture, PremulImage, TextureBlend},
};
use glam::DVec2;
use image::RgbaImage;

fn walk(scene: &Scene, samples: usize, seed: u64, images: ImageMode) -> armsim::Trajectory {
    scene
        .random_walk(&WalkSpec {
            samples,
            seed,
            images,
            ..WalkSpec::default()
        })
        .expect("walk")
}

/// Renders the model's parts at `shape` with `chosen`/`weights` (or `own` textures, one per
/// part, weight 1) over `background`.
fn render(
    model: &ImageModel,
    background: &RgbaImage,
    shape: &[DVec2],
    chosen: &[usize],
    weights: &[f64],
    own: Option<&[CanonicalTexture]>,
) -> RgbaImage {
    let size = model.image_size();
    let mut warper = BlendWarper::new();
    let mut layer = PremulImage::new(size.0, size.1).expect("diag");
    let mut vertices = Vec::new();
    let mut image = background.clone();
    for (k, part) in model.parts().iter().enumerate() {
        part.mesh()
            .vertices_for(&shape[part.points()], &mut vertices)
            .expect("diag");
        let blend = match own {
            Some(t) => TextureBlend::chosen(std::slice::from_ref(&t[k]), &[0], &[1.0]),
            None => TextureBlend::chosen(part.textures(), chosen, weights),
        };
        warper
            .warp_into(part.mesh(), blend, &vertices, &mut layer)
            .expect("diag");
        image = armsim::composite(&image, &layer).expect("diag");
    }
    image
}

fn rms(a: &[DVec2], b: &[DVec2]) -> f64 {
    (a.iter()
        .zip(b)
        .map(|(p, q)| p.distance_squared(*q))
        .sum::<f64>()
        / a.len() as f64)
        .sqrt()
}

#[test]
#[ignore = "diagnostic: prints tables"]
fn diag() {
    let scene = Preset::Paper.scene();
    let t = walk(&scene, 500, 1, ImageMode::Render);
    let mut lp = LearnParams::new(1.0);
    match std::env::var("KERNEL").as_deref() {
        Ok("tps") => lp = lp.with_rbf(RbfParams::new(Kernel::ThinPlate).with_tail(Tail::Affine)),
        Ok("cubic") => lp = lp.with_rbf(RbfParams::new(Kernel::Cubic).with_tail(Tail::Affine)),
        _ => {}
    }
    let learned = learn_trajectory(&t.seq, lp).expect("diag");
    let model = ImageModel::new(&t.seq, &learned, ImageOptions::new()).expect("diag");
    let background = scene.backdrop();
    let ex = t.seq.examples();
    let held_out = walk(&scene, 400, 2, ImageMode::None);
    let mut out = ImageSynthesis::new();
    let rbfp = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
    let gparams: Vec<&[f64]> = ex.iter().map(|e| e.param.as_slice()).collect();
    let gvalues: Vec<Vec<f64>> = ex.iter().map(|e| e.shape_flat()).collect();
    let global = exsets_core::rbf::Rbf::fit(&rbfp, &gparams, &gvalues).expect("diag");
    let to_pts =
        |v: &[f64]| -> Vec<DVec2> { v.chunks(2).map(|c| DVec2::new(c[0], c[1])).collect() };
    println!(
        "ROW kind set full tshape_stex sshape_ttex ceiling tshape_near sshape_near shape_rms bound dnear ncent wmin wabs elbow_truth elbow_near win_px"
    );
    for q in held_out.seq.examples() {
        model.synthesize_into(&q.param, &mut out).expect("diag");
        let s = out.synthesis();
        if s.clamped {
            continue;
        }
        let set = s.set.expect("diag");
        let sm = model.set_model();
        let kind = if sm.region(set).contains(&q.param) {
            "region"
        } else {
            "margin"
        };
        let at = DVec2::new(q.param[0], q.param[1]);
        let truth = scene.truth(at).expect("diag");
        let timg = scene.render(&truth.pose);
        let window = armsim::Window::around(&[&truth.contour, &s.shape], timg.dimensions());
        let p = |img: &RgbaImage| armsim::psnr(&timg, img, window).expect("diag");
        let full = p(&armsim::composite(&background, out.image().expect("diag")).expect("diag"));
        let chosen = out.texture_indices().to_vec();
        let weights = out.weights().to_vec();
        let a = p(&render(
            &model,
            &background,
            &truth.contour,
            &chosen,
            &weights,
            None,
        ));
        let own: Vec<CanonicalTexture> = model
            .parts()
            .iter()
            .map(|part| {
                CanonicalTexture::from_rgba(part.mesh(), &timg, &truth.contour[part.points()])
                    .expect("diag")
            })
            .collect();
        let b = p(&render(&model, &background, &s.shape, &[], &[], Some(&own)));
        let c = p(&render(
            &model,
            &background,
            &truth.contour,
            &[],
            &[],
            Some(&own),
        ));
        // nearest centre
        let centres = sm.centres(set);
        let (mut best, mut bk) = (f64::INFINITY, 0);
        for (k, &i) in centres.iter().enumerate() {
            let d = DVec2::new(ex[i].param[0], ex[i].param[1]).distance(at);
            if d < best {
                best = d;
                bk = k;
            }
        }
        let one: Vec<f64> = (0..chosen.len())
            .map(|k| f64::from(u8::from(k == bk)))
            .collect();
        let e = p(&render(
            &model,
            &background,
            &truth.contour,
            &chosen,
            &one,
            None,
        ));
        let f = p(&render(&model, &background, &s.shape, &chosen, &one, None));
        let mut alt = String::new();
        let mut other = ImageSynthesis::new();
        for k in 0..sm.set_count() {
            if !sm.covers(k, &q.param) {
                continue;
            }
            model
                .synthesize_with_set_into(k, &q.param, &mut other)
                .expect("diag");
            let o = other.synthesis();
            let w = armsim::Window::around(&[&truth.contour, &o.shape], timg.dimensions());
            let v = armsim::psnr(
                &timg,
                &armsim::composite(&background, other.image().expect("diag")).expect("diag"),
                w,
            )
            .expect("diag");
            alt.push_str(&format!(
                " {k}:{}:{v:.2}:{:.3}:{:.2}",
                if sm.region(k).contains(&q.param) {
                    "R"
                } else {
                    "M"
                },
                rms(&o.shape, &truth.contour),
                o.bound.unwrap_or(f64::NAN)
            ));
        }
        println!("ALT {kind} {set}{alt}");
        if kind == "margin" {
            let mut near: Vec<(f64, usize)> = (0..ex.len())
                .map(|i| (DVec2::new(ex[i].param[0], ex[i].param[1]).distance(at), i))
                .collect();
            near.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut line = format!(
                "NEAR {set} rms={:.3} full={full:.2}",
                rms(&s.shape, &truth.contour)
            );
            for &(d, i) in near.iter().take(6) {
                model
                    .synthesize_with_set_into(set, &ex[i].param, &mut other)
                    .expect("diag");
                let e = rms(&other.synthesis().shape, &ex[i].shape);
                let c = centres.contains(&i);
                let same = t.elbows[i] == truth.elbow;
                line.push_str(&format!(
                    " [{d:.1} {} {} e={e:.2}]",
                    if c { "C" } else { "-" },
                    if same { "s" } else { "X" }
                ));
            }
            println!("{line}");
            let mut var = format!(
                "VAR {set} base={full:.2}:{:.3} r={:.1}",
                rms(&s.shape, &truth.contour),
                at.distance(DVec2::new(64.0, 150.0))
            );
            let g = to_pts(&global.eval(&q.param).expect("diag"));
            let gp = p(&render(&model, &background, &g, &chosen, &weights, None));
            var.push_str(&format!(" global={gp:.2}:{:.3}", rms(&g, &truth.contour)));
            for (name, kk, oracle) in [
                ("ext3o", 3, true),
                ("ext6o", 6, true),
                ("ext3e", 3, false),
                ("ext6e", 6, false),
                ("ext12e", 12, false),
            ] {
                let mut cs: Vec<usize> = centres.to_vec();
                let mut added = 0;
                for &(_, i) in &near {
                    if added == kk {
                        break;
                    }
                    if cs.contains(&i) {
                        continue;
                    }
                    let ok = if oracle {
                        t.elbows[i] == truth.elbow
                    } else {
                        model
                            .synthesize_with_set_into(set, &ex[i].param, &mut other)
                            .expect("diag");
                        rms(&other.synthesis().shape, &ex[i].shape) < 4.0
                    };
                    if ok {
                        cs.push(i);
                        added += 1;
                    }
                }
                let pr: Vec<&[f64]> = cs.iter().map(|&i| ex[i].param.as_slice()).collect();
                let vs: Vec<Vec<f64>> = cs.iter().map(|&i| ex[i].shape_flat()).collect();
                let net = exsets_core::rbf::Rbf::fit(&rbfp, &pr, &vs).expect("diag");
                let sh = to_pts(&net.eval(&q.param).expect("diag"));
                let v = p(&render(&model, &background, &sh, &chosen, &weights, None));
                var.push_str(&format!(" {name}={v:.2}:{:.3}", rms(&sh, &truth.contour)));
            }
            // A triangle of nearby examples holding the query: smallest circumradius.
            let pt = |i: usize| DVec2::new(ex[i].param[0], ex[i].param[1]);
            let cand: Vec<usize> = near.iter().take(16).map(|&(_, i)| i).collect();
            let mut best: Option<(f64, [usize; 3], [f64; 3])> = None;
            for a in 0..cand.len() {
                for b in a + 1..cand.len() {
                    for c in b + 1..cand.len() {
                        let (pa, pb, pc) = (pt(cand[a]), pt(cand[b]), pt(cand[c]));
                        let det = (pb - pa).perp_dot(pc - pa);
                        if det.abs() < 1e-9 {
                            continue;
                        }
                        let l1 = (pb - at).perp_dot(pc - at) / det;
                        let l2 = (pc - at).perp_dot(pa - at) / det;
                        let l3 = 1.0 - l1 - l2;
                        if l1 < -1e-12 || l2 < -1e-12 || l3 < -1e-12 {
                            continue;
                        }
                        let (ab, bc, ca) = (pa.distance(pb), pb.distance(pc), pc.distance(pa));
                        let radius = ab * bc * ca / (2.0 * det.abs());
                        if best.is_none_or(|(r, _, _)| radius < r) {
                            best = Some((radius, [cand[a], cand[b], cand[c]], [l1, l2, l3]));
                        }
                    }
                }
            }
            if let Some((_, tri, lam)) = best {
                let mut pl = vec![DVec2::ZERO; s.shape.len()];
                let mut corr = s.shape.clone();
                for (&i, &l) in tri.iter().zip(&lam) {
                    model
                        .synthesize_with_set_into(set, &ex[i].param, &mut other)
                        .expect("diag");
                    for k in 0..pl.len() {
                        pl[k] += l * ex[i].shape[k];
                        corr[k] += l * (ex[i].shape[k] - other.synthesis().shape[k]);
                    }
                }
                let tex = model.textured_examples();
                let tri_t: Vec<usize> = tri
                    .iter()
                    .filter_map(|i| tex.binary_search(i).ok())
                    .collect();
                let v = p(&render(&model, &background, &pl, &chosen, &weights, None));
                var.push_str(&format!(" pl={v:.2}:{:.3}", rms(&pl, &truth.contour)));
                let v = p(&render(&model, &background, &corr, &chosen, &weights, None));
                var.push_str(&format!(" corr={v:.2}:{:.3}", rms(&corr, &truth.contour)));
                if tri_t.len() == 3 {
                    let v = p(&render(
                        &model,
                        &background,
                        &truth.contour,
                        &tri_t,
                        &lam,
                        None,
                    ));
                    var.push_str(&format!(" tpl_t={v:.2}:0"));
                    let v = p(&render(&model, &background, &pl, &tri_t, &lam, None));
                    var.push_str(&format!(" pl_pl={v:.2}:{:.3}", rms(&pl, &truth.contour)));
                } else {
                    var.push_str(" tpl_t=nan:0 pl_pl=nan:0");
                }
                let elb: String = tri
                    .iter()
                    .map(|&i| if t.elbows[i] == truth.elbow { 's' } else { 'X' })
                    .collect();
                var.push_str(&format!(" tri={elb}:0"));
            }
            println!("{var}");
        }
        let wmin = weights.iter().copied().fold(f64::INFINITY, f64::min);
        let wabs: f64 = weights.iter().map(|w| w.abs()).sum();
        println!(
            "ROW {kind} {set} {full:.2} {a:.2} {b:.2} {c:.2} {e:.2} {f:.2} {:.3} {:.3} {best:.2} {} {wmin:.3} {wabs:.3} {:?} {:?} {}",
            rms(&s.shape, &truth.contour),
            s.bound.unwrap_or(f64::NAN),
            centres.len(),
            truth.elbow,
            t.elbows[centres[bk]],
            window.width() * window.height()
        );
    }
}

#[test]
#[ignore = "diagnostic: prints tables"]
fn all_queries() {
    let scene = Preset::Paper.scene();
    let t = walk(&scene, 500, 1, ImageMode::Render);
    let learned = learn_trajectory(&t.seq, LearnParams::new(1.0)).expect("diag");
    let model = ImageModel::new(&t.seq, &learned, ImageOptions::new()).expect("diag");
    let background = scene.backdrop();
    let held_out = walk(&scene, 400, 2, ImageMode::None);
    let mut out = ImageSynthesis::new();
    let (mut all, mut clamped, mut newly) = (Vec::new(), Vec::new(), 0);
    let (mut newly_v, mut free_bad) = (Vec::new(), 0);
    let mut rmss = Vec::new();
    for q in held_out.seq.examples() {
        model.synthesize_into(&q.param, &mut out).expect("diag");
        let s = out.synthesis();
        let at = DVec2::new(q.param[0], q.param[1]);
        let truth = scene.truth(at).expect("diag");
        let timg = scene.render(&truth.pose);
        let window = armsim::Window::around(&[&truth.contour, &s.shape], timg.dimensions());
        let v = armsim::psnr(
            &timg,
            &armsim::composite(&background, out.image().expect("diag")).expect("diag"),
            window,
        )
        .expect("diag");
        all.push(v);
        rmss.push(rms(&s.shape, &truth.contour));
        if !s.clamped && rms(&s.shape, &truth.contour) > 1.0 {
            free_bad += 1;
        }
        if s.clamped {
            clamped.push(v);
            if (0..model.set_model().set_count()).any(|k| {
                model
                    .set_model()
                    .margin(k)
                    .is_some_and(|m| m.contains(&q.param))
            }) {
                newly += 1;
                newly_v.push(v);
            }
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let invalid = rmss.iter().filter(|&&r| r > 1.0).count();
    println!(
        "ALLQ n={} mean {:.2} | clamped n={} mean {:.2} (in some margin polygon: {newly}) | true shape error > eps: {invalid}, mean rms {:.3} | newly clamped mean {:.2} | unclamped > eps: {free_bad}",
        all.len(),
        mean(&all),
        clamped.len(),
        mean(&clamped),
        mean(&rmss),
        mean(&newly_v)
    );
}
