//! The per-frame `*_into` calls allocate nothing once warm: counted by a global allocator
//! that tallies the allocations of the thread that asks for it.

// A global allocator must implement the unsafe `GlobalAlloc` trait; this test binary is the
// only place in the workspace that does, and it forwards every call to `System` unchanged.
#![allow(unsafe_code, reason = "a counting GlobalAlloc that forwards to System")]

mod warp_support;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use exsets_core::warp::{
    BlendWarper, CanonicalMesh, CanonicalTexture, MeshOptions, PremulImage, TextureBlend, Warper,
};
use glam::DVec2;
use warp_support::{arm_contour, pattern, render};

struct Counting;

thread_local! {
    /// Allocations made by this thread while counting, or `None` when not counting.
    static COUNT: Cell<Option<usize>> = const { Cell::new(None) };
}

// SAFETY: every method forwards to `System` with the caller's arguments; the bookkeeping
// touches only a `const`-initialised thread-local `Cell`, which never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        tally();
        // SAFETY: forwarded contract.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        tally();
        // SAFETY: forwarded contract.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        tally();
        // SAFETY: forwarded contract.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded contract.
        unsafe { System.dealloc(ptr, layout) }
    }
}

fn tally() {
    // `try_with`: the thread-local may already be gone while a thread shuts down.
    let _ = COUNT.try_with(|c| c.set(c.get().map(|n| n + 1)));
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Allocations `f` makes on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    COUNT.with(|c| c.set(Some(0)));
    f();
    COUNT.with(|c| c.replace(None)).unwrap_or(0)
}

#[test]
fn warm_synthesis_and_warp_allocate_nothing() {
    let size = (256, 200);
    let arm =
        |a1: f64, bend: f64| arm_contour(DVec2::new(30.0, 100.0), 110.0, 90.0, a1, bend, 40.0);
    let mesh = CanonicalMesh::new(
        &arm(-0.1, 0.0),
        MeshOptions::default().with_interior_spacing_px(10.0),
    )
    .unwrap();
    let textures: Vec<CanonicalTexture> = (0..4)
        .map(|i| {
            let c = arm(-0.2 + 0.1 * f64::from(i), -0.6 + 0.4 * f64::from(i));
            let img = render(&c, size, |p| pattern(p, 10.0 + f64::from(i)));
            CanonicalTexture::from_rgba(&mesh, &img, &c).unwrap()
        })
        .collect();
    let weights = [0.4, 0.3, -0.1, 0.4];
    let mut out = PremulImage::new(size.0, size.1).unwrap();

    // Warm: both shapes once (the boundary scratch sizes itself to the longer silhouette).
    let mut shapes = [Vec::new(), Vec::new()];
    mesh.vertices_for(&arm(-0.25, 0.5), &mut shapes[0]).unwrap();
    mesh.vertices_for(&arm(-0.3, 1.1), &mut shapes[1]).unwrap();
    let mut synth = BlendWarper::new();
    for dst in &shapes {
        synth
            .warp_into(&mesh, TextureBlend::new(&textures, &weights), dst, &mut out)
            .unwrap();
    }
    let n = allocations(|| {
        for w in [weights, [0.0, 1.0, 0.0, 0.0], [1.5, 0.0, -0.5, 0.0]] {
            for dst in &shapes {
                synth
                    .warp_into(&mesh, TextureBlend::new(&textures, &w), dst, &mut out)
                    .unwrap();
            }
        }
    });
    assert_eq!(n, 0, "BlendWarper::warp_into allocated {n} times when warm");
    let dst = &shapes[1];

    let mut warper = Warper::new();
    let src = textures[0].image();
    let frame = mesh.frame_vertices();
    warper
        .warp_into(src, frame, dst, mesh.triangles(), &mut out)
        .unwrap();
    let n = allocations(|| {
        warper
            .warp_into(src, frame, dst, mesh.triangles(), &mut out)
            .unwrap();
    });
    assert_eq!(n, 0, "Warper::warp_into allocated {n} times when warm");

    // The counter itself works.
    assert!(allocations(|| drop(std::hint::black_box(vec![1u8; 10]))) >= 1);
}
