//! The kernels allocate nothing after `Workspace::new` (a counting global allocator).
//!
//! The only `unsafe` of the project: a `GlobalAlloc` impl must be `unsafe` by definition.
#![allow(unsafe_code)]

use denoc::dynamics::{self, Workspace};
use denoc::model::samples::random_chain;
use denoc::Robot;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Allocations made by this thread (the test harness's own threads allocate too).
    static THREAD_ALLOCATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

fn count_one() {
    ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    let _ = THREAD_ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

fn on_this_thread() -> usize {
    THREAD_ALLOCATIONS.with(|c| c.get())
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The count is global: the tests of this file take turns.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

#[test]
fn kernels_allocate_nothing() {
    let _turn = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let robot = Robot::new(random_chain(7, 3, 0.3)).unwrap();
    let mut ws = Workspace::new(&robot);
    let q = [0.1, -0.2, 0.3, 0.4, -0.5, 0.6, 0.7];
    let qd = [0.5; 7];
    let qdd = [-0.3; 7];
    let tau = [2.0; 7];
    let before = on_this_thread();
    for _ in 0..10 {
        std::hint::black_box(dynamics::gim(&robot, &mut ws, &q).unwrap());
        std::hint::black_box(dynamics::inverse_dynamics(&robot, &mut ws, &q, &qd, &qdd).unwrap());
        std::hint::black_box(dynamics::gravity(&robot, &mut ws, &q).unwrap());
        std::hint::black_box(dynamics::forward_kinematics(&robot, &mut ws, &q).unwrap());
        std::hint::black_box(dynamics::coriolis(&robot, &mut ws, &q, &qd).unwrap());
        std::hint::black_box(dynamics::nonlinear_effects(&robot, &mut ws, &q, &qd).unwrap());
        std::hint::black_box(dynamics::forward_dynamics(&robot, &mut ws, &q, &qd, &tau).unwrap());
        std::hint::black_box(dynamics::forward_dynamics_cholesky(&robot, &mut ws, &q, &qd, &tau).unwrap());
    }
    let after = on_this_thread();
    assert_eq!(after - before, 0, "kernels allocated {} times", after - before);
}

#[test]
fn a_batch_allocates_nothing_per_state() {
    let _turn = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    use denoc::dynamics::batch::{batch, batch_with, Kernel};
    let robot = Robot::new(random_chain(6, 11, 0.3)).unwrap();
    let mut ws = Workspace::new(&robot);
    let states = 1000;
    let x: Vec<f64> = (0..states * 6).map(|k| (k as f64 * 0.7).sin()).collect();
    for kernel in Kernel::ALL {
        let inputs = vec![x.as_slice(); kernel.inputs().len()];
        let mut out = vec![0.0; states * kernel.width(6)];
        let before = on_this_thread();
        batch_with(&robot, &mut ws, kernel, &inputs, &mut out).unwrap();
        let after = on_this_thread();
        assert_eq!(after - before, 0, "{kernel:?}: batch_with allocated {} times", after - before);
    }
    // on all cores: one workspace per chunk of 64 states (and a little of rayon's
    // bookkeeping), nothing per state
    let count = |states: usize| {
        let x: Vec<f64> = (0..states * 6).map(|k| (k as f64 * 0.3).cos()).collect();
        let mut out = vec![0.0; states * 36];
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        batch(&robot, Kernel::Gim, &[&x], &mut out).unwrap();
        ALLOCATIONS.load(Ordering::SeqCst) - before
    };
    count(1000); // rayon's pool starts on first use
    let per_workspace = {
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        std::hint::black_box(Workspace::new(&robot));
        ALLOCATIONS.load(Ordering::SeqCst) - before
    };
    for states in [1000_usize, 4000] {
        let chunks = states.div_ceil(64);
        let allocations = count(states);
        assert!(
            allocations <= chunks * (per_workspace + 2) + 16,
            "{states} states in {chunks} chunks: {allocations} allocations ({per_workspace} per workspace)"
        );
    }
}

#[test]
fn derivative_kernels_allocate_nothing() {
    let _turn = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    // 11 joints: 22 directions, three dual passes with the last one padded
    let robot = Robot::new(random_chain(11, 5, 0.3)).unwrap();
    let mut dws = dynamics::DerivativeWorkspace::new(&robot);
    let q: Vec<f64> = (0..11).map(|k| 0.1 * k as f64 - 0.4).collect();
    let (qd, qdd, tau) = ([0.5; 11], [-0.3; 11], [2.0; 11]);
    let before = on_this_thread();
    for _ in 0..10 {
        std::hint::black_box(dynamics::inverse_derivatives(&robot, &mut dws, &q, &qd, &qdd).unwrap());
        std::hint::black_box(dynamics::forward_derivatives(&robot, &mut dws, &q, &qd, &tau).unwrap());
        std::hint::black_box(dynamics::gravity_derivatives(&robot, &mut dws, &q).unwrap());
        std::hint::black_box(dynamics::minverse(&robot, &mut dws, &q).unwrap());
    }
    let after = on_this_thread();
    assert_eq!(after - before, 0, "derivative kernels allocated {} times", after - before);
}
