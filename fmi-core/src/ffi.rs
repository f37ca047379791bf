//! The C-boundary plumbing both standards share, and the only module of the core with unsafe
//! code: an instance behind an opaque pointer (fmi2Component, fmi3Instance) with a tag that
//! recognises the runtime's own instances, the conversion of C strings and (pointer, length)
//! pairs, and the calls both standards have with one meaning ([`Call`]), written once. Each
//! standard's ffi module calls these with its C types; no panic unwinds out of them.

use std::ffi::{c_char, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::instance::{Error, FmuState, Instance};
use crate::logging::Logger;
use crate::model::Model;
use crate::states::{Call, Dialect};

/// What the opaque pointer points to: a tag (one per standard), then the instance.
#[repr(C)]
struct Component<T> {
    tag: u64,
    inst: T,
}

/// The opaque pointer of a new instance tagged `tag`; free it with [`free`] and the same tag.
pub fn into_handle<T>(inst: T, tag: u64) -> *mut c_void {
    Box::into_raw(Box::new(Component { tag, inst })) as *mut c_void
}

/// Runs `f` on the instance behind `c`: `refused` for NULL or a pointer that is not one of the
/// instances tagged `tag` (there is no logger to report to), and for a panic anywhere in `f`.
///
/// # Safety
/// `c` is NULL or a pointer returned by `into_handle::<T>` and not yet freed.
pub unsafe fn with<T, R: Copy>(c: *mut c_void, tag: u64, refused: R, f: impl FnOnce(&mut T) -> R) -> R {
    if c.is_null() {
        return refused;
    }
    // SAFETY: by the caller's contract `c` came from `into_handle::<T>` (a Box<Component<T>>) and
    // is live; the tag catches some misuse (an instance of another model or standard) on a
    // best-effort basis. The importer calls one instance from one thread at a time (FMI 2.0
    // section 2.1.5, FMI 3.0 section 2.2.2), so the exclusive borrow is unique.
    let comp = unsafe { &mut *(c as *mut Component<T>) };
    if comp.tag != tag {
        return refused;
    }
    catch_unwind(AssertUnwindSafe(|| f(&mut comp.inst))).unwrap_or(refused)
}

/// A standard's C statuses for a call that succeeded, succeeded with a warning, and failed.
#[derive(Clone, Copy)]
pub struct Statuses<S> {
    pub ok: S,
    pub warning: S,
    pub error: S,
}

/// Runs the C call `f` on the instance behind `c` as [`with`] does (`error` for NULL, a
/// foreign pointer or a panic) and returns `warning` for `ok` when the call logged a warning
/// (FMI 2.0 section 2.1.3, FMI 3.0 section 2.2.3): `logger` is the instance's.
///
/// # Safety
/// `c` is NULL or a pointer returned by `into_handle::<T>` and not yet freed.
pub unsafe fn call<T, S: Copy + PartialEq>(
    c: *mut c_void,
    tag: u64,
    st: Statuses<S>,
    logger: fn(&mut T) -> &mut Logger,
    f: impl FnOnce(&mut T) -> S,
) -> S {
    let call = |inst: &mut T| {
        logger(inst).take_warned();
        let s = f(inst);
        logger(inst).status_of_call(s, st.ok, st.warning)
    };
    // SAFETY: the caller's contract.
    unsafe { with(c, tag, st.error, call) }
}

/// Frees the instance behind `c` (and with it every FMU state it holds).
///
/// # Safety
/// `c` is NULL or a pointer returned by `into_handle::<T>`; it is invalid afterwards.
pub unsafe fn free<T>(c: *mut c_void, tag: u64) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let comp = c as *mut Component<T>;
        // SAFETY: `c` came from `into_handle::<T>` (caller's contract). The tag is cleared before
        // the box is dropped, so a second free of the same pointer is refused as long as the
        // allocator has not reused the memory.
        unsafe {
            if (*comp).tag == tag {
                (*comp).tag = 0;
                drop(Box::from_raw(comp));
            }
        }
    }));
}

/// # Safety
/// `p` is NULL or a NUL-terminated string valid during the call.
pub unsafe fn cstr<'a>(p: *const c_char) -> Option<&'a CStr> {
    // SAFETY: non-NULL `p` is NUL-terminated and valid during the call (caller's contract).
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
}

/// A slice from a (pointer, length) pair: NULL with n > 0 is an error naming the argument.
///
/// # Safety
/// Non-NULL `p` points to `n` initialised elements valid during the call.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("{what} is NULL but nvr = {n}"))
    } else {
        // SAFETY: the caller's contract; n > 0 and p non-NULL were checked.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// # Safety
/// Non-NULL `p` points to `n` writable elements valid during the call, aliased by nothing else.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("{what} is NULL but nvr = {n}"))
    } else {
        // SAFETY: the caller's contract; n > 0 and p non-NULL were checked.
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// The four arrays of GetDirectionalDerivative and GetAdjointDerivative (unknowns, knowns,
/// seed, sensitivity), each with its count and its name in the standard's signature.
pub type PartialArrays<'a> = (&'a [u32], &'a [u32], &'a [f64], &'a mut [f64]);

/// # Safety
/// Each non-NULL pointer points to as many elements as its count says, valid during the call;
/// `sensitivity` is aliased by nothing else.
pub unsafe fn partial_arrays<'a>(
    (unknowns, n_unknowns): (*const u32, usize),
    (knowns, n_knowns): (*const u32, usize),
    (seed, n_seed): (*const f64, usize),
    (sensitivity, n_sensitivity): (*mut f64, usize),
    names: [&str; 4],
) -> Result<PartialArrays<'a>, String> {
    // SAFETY: the caller's contract, passed on to slice and slice_mut.
    unsafe {
        Ok((
            slice(unknowns, n_unknowns, names[0])?,
            slice(knowns, n_knowns, names[1])?,
            slice(seed, n_seed, names[2])?,
            slice_mut(sensitivity, n_sensitivity, names[3])?,
        ))
    }
}

/// The `n` category names of SetDebugLogging.
///
/// # Safety
/// Non-NULL `cats` points to `n` pointers, each NULL or a NUL-terminated string, valid during
/// the call.
pub unsafe fn category_names<'a>(cats: *const *const c_char, n: usize) -> Result<Vec<&'a str>, String> {
    // SAFETY: the caller's contract.
    let ptrs = unsafe { slice(cats, n, "categories")? };
    let mut names = Vec::with_capacity(n);
    for (i, p) in ptrs.iter().enumerate() {
        // SAFETY: each pointer is NULL or a NUL-terminated string (the caller's contract).
        let s = unsafe { cstr(*p) }.and_then(|s| s.to_str().ok());
        names.push(s.ok_or_else(|| format!("category {i} is NULL or not UTF-8"))?);
    }
    Ok(names)
}

// ---------------------------------------------------------------------------------------------
// The calls both standards share ([`Call`]), written once over the core's instance; each
// standard's ffi module forwards to them with [`shared_calls!`]. An FMU state handle is a
// `*mut c_void` in both (fmi2FMUstate, fmi3FMUState): the address of a state the instance
// holds, looked up and never dereferenced. A NULL argument is an error of the call's guard,
// logged under the standard's name of the function.

type Handle = *mut c_void;

fn handle<D: Dialect>(s: Handle) -> Result<FmuState, String> {
    FmuState::passed::<D>(s as usize)
}

/// A standard's C Boolean: fmi2Boolean (an int, fmi2True = 1) or fmi3Boolean (a bool).
pub trait CBoolean: Copy + From<bool> {
    fn is_true(self) -> bool;
}
impl CBoolean for i32 {
    fn is_true(self) -> bool {
        self != 0
    }
}
impl CBoolean for bool {
    fn is_true(self) -> bool {
        self
    }
}

/// SetDebugLogging with the importer's `n` category names (none: every category).
///
/// # Safety
/// Non-NULL `cats` points to `n` pointers, each NULL or a NUL-terminated string.
pub unsafe fn set_debug_logging<M: Model, D: Dialect>(
    inst: &mut Instance<M, D>,
    on: bool,
    n: usize,
    cats: *const *const c_char,
) -> Result<(), Error> {
    inst.call(Call::SetDebugLogging, |c| {
        // SAFETY: the caller's contract.
        let names = unsafe { category_names(cats, n)? };
        c.logger.set_debug_logging(on, &names)
    })
}

/// GetFMUState: a new state, or the one `*s` names overwritten.
///
/// # Safety
/// `s` is NULL or points to a handle, writable.
pub unsafe fn get_fmu_state<M: Model, D: Dialect>(inst: &mut Instance<M, D>, s: *mut Handle) -> Result<(), Error> {
    inst.call(Call::GetFmuState, |c| {
        if s.is_null() {
            return Err(format!("the {} pointer is NULL", D::FMU_STATE));
        }
        // SAFETY: `s` is non-NULL and points to a writable handle (the caller's contract).
        unsafe {
            let h = c.get_fmu_state(FmuState::from_addr(*s as usize))?;
            *s = h.addr() as Handle;
        }
        Ok(())
    })
}

/// SetFMUState.
pub fn set_fmu_state<M: Model, D: Dialect>(inst: &mut Instance<M, D>, s: Handle) -> Result<(), Error> {
    inst.call(Call::SetFmuState, |c| c.set_fmu_state(handle::<D>(s)?))
}

/// FreeFMUState: a NULL pointer or handle is ignored, as both standards say; `*s` is NULL after.
///
/// # Safety
/// `s` is NULL or points to a handle, writable.
pub unsafe fn free_fmu_state<M: Model, D: Dialect>(inst: &mut Instance<M, D>, s: *mut Handle) -> Result<(), Error> {
    // SAFETY: a non-NULL `s` points to a writable handle (the caller's contract).
    unsafe {
        let h = if s.is_null() { None } else { FmuState::from_addr(*s as usize) };
        inst.call(Call::FreeFmuState, |c| c.free_fmu_state(h))?;
        if !s.is_null() {
            *s = std::ptr::null_mut();
        }
    }
    Ok(())
}

/// SerializedFMUStateSize.
///
/// # Safety
/// `size` is NULL or writable.
pub unsafe fn serialized_fmu_state_size<M: Model, D: Dialect>(
    inst: &mut Instance<M, D>,
    s: Handle,
    size: *mut usize,
) -> Result<(), Error> {
    inst.call(Call::SerializedFmuStateSize, |c| {
        let h = handle::<D>(s)?;
        if size.is_null() {
            return Err("size is NULL".into());
        }
        let n = c.serialize_fmu_state(h)?.len();
        // SAFETY: `size` is non-NULL and writable (the caller's contract).
        unsafe { *size = n };
        Ok(())
    })
}

/// SerializeFMUState into the importer's buffer of `size` bytes.
///
/// # Safety
/// `buf` is NULL or holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model, D: Dialect>(
    inst: &mut Instance<M, D>,
    s: Handle,
    buf: *mut u8,
    size: usize,
) -> Result<(), Error> {
    inst.call(Call::SerializeFmuState, |c| {
        let h = handle::<D>(s)?;
        // SAFETY: a non-NULL `buf` holds `size` writable bytes (the caller's contract).
        let out = (!buf.is_null() && size > 0).then(|| unsafe { std::slice::from_raw_parts_mut(buf, size) });
        c.serialize_into(h, out, size)
    })
}

/// DeserializeFMUState: a new state of this instance, checked by the core.
///
/// # Safety
/// `buf` is NULL or holds `size` bytes; `s` is NULL or writable.
pub unsafe fn deserialize_fmu_state<M: Model, D: Dialect>(
    inst: &mut Instance<M, D>,
    buf: *const u8,
    size: usize,
    s: *mut Handle,
) -> Result<(), Error> {
    inst.call(Call::DeserializeFmuState, |c| {
        if s.is_null() {
            return Err(format!("the {} pointer is NULL", D::FMU_STATE));
        }
        // SAFETY: `buf` holds `size` bytes and `s` is writable (the caller's contract).
        unsafe {
            let h = c.deserialize_fmu_state(slice(buf, size, "serializedState")?)?;
            *s = h.addr() as Handle;
        }
        Ok(())
    })
}

/// CompletedIntegratorStep: the two flags in the standard's Boolean `B`.
///
/// # Safety
/// `enter_event_mode` and `terminate` are NULL or writable.
pub unsafe fn completed_integrator_step<M: Model, D: Dialect, B: CBoolean>(
    inst: &mut Instance<M, D>,
    enter_event_mode: *mut B,
    terminate: *mut B,
) -> Result<(), Error> {
    inst.call(Call::CompletedIntegratorStep, |c| {
        if enter_event_mode.is_null() || terminate.is_null() {
            return Err("enterEventMode or terminateSimulation is NULL".into());
        }
        let e = c.completed_integrator_step()?;
        // SAFETY: both are non-NULL and writable (the caller's contract).
        unsafe {
            *enter_event_mode = B::from(e.enter_event_mode);
            *terminate = B::from(e.terminate_simulation);
        }
        Ok(())
    })
}

/// SetContinuousStates.
///
/// # Safety
/// Non-NULL `x` points to `n` values.
pub unsafe fn set_continuous_states<M: Model, D: Dialect>(
    inst: &mut Instance<M, D>,
    x: *const f64,
    n: usize,
) -> Result<(), Error> {
    let what = inst.named(Call::SetContinuousStates).arrays[0];
    // SAFETY: the caller's contract.
    inst.call(Call::SetContinuousStates, |c| c.set_continuous_states(unsafe { slice(x, n, what)? }))
}

/// The vectors Model Exchange reads (`call`: GetDerivatives, GetEventIndicators,
/// GetContinuousStates or GetNominals), written into `x`.
///
/// # Safety
/// Non-NULL `x` points to `n` writable values.
pub unsafe fn get_vector<M: Model, D: Dialect>(
    inst: &mut Instance<M, D>,
    call: Call,
    x: *mut f64,
    n: usize,
) -> Result<(), Error> {
    let what = inst.named(call).arrays[0];
    inst.call(call, |c| {
        // SAFETY: the caller's contract.
        let out = unsafe { slice_mut(x, n, what)? };
        match call {
            Call::GetDerivatives => c.get_derivatives(out),
            Call::GetEventIndicators => c.get_event_indicators(out),
            Call::GetContinuousStates => c.get_continuous_states(out),
            _ => c.get_nominals(out),
        }
    })
}

/// One (pointer, count) argument pair of the C signature.
pub type Array<P> = (P, usize);

/// GetDirectionalDerivative (`call`), or GetAdjointDerivative: sensitivity = J seed or J^T seed
/// (crate::jacobian), with the arrays of unknowns, knowns, seed and sensitivity.
///
/// # Safety
/// Each non-NULL pointer points to as many elements as its count says; `sensitivity` writable.
pub unsafe fn partial_derivatives<M: Model, D: Dialect>(
    inst: &mut Instance<M, D>,
    call: Call,
    (unknowns, knowns): (Array<*const u32>, Array<*const u32>),
    (seed, sensitivity): (Array<*const f64>, Array<*mut f64>),
) -> Result<(), Error> {
    let n = inst.named(call).arrays;
    let names = [n[0], n[1], n[2], n[3]];
    inst.call(call, |c| {
        // SAFETY: the caller's contract.
        let (u, k, s, out) = unsafe { partial_arrays(unknowns, knowns, seed, sensitivity, names)? };
        if call == Call::GetAdjointDerivative {
            c.adjoint_derivative(u, k, s, out)
        } else {
            c.directional_derivative(u, k, s, out)
        }
    })
}

/// Declares, in a standard's ffi module, its forwards of the shared calls to the functions
/// above: `pub unsafe fn get_fmu_state<M: Model>(c, s) -> status` and the others, each through
/// the module's `with` (NULL, a foreign pointer, a panic) on the instance's `core`, mapped by the
/// module's `status`. `$byte` is the standard's byte type, `$bool` its Boolean.
#[macro_export]
macro_rules! shared_calls {
    ($inst:ty => $status:ty; byte: $byte:ty, boolean: $bool:ty) => {
        /// # Safety
        /// See `with`; `cats` is NULL or points to `n` strings.
        pub unsafe fn set_debug_logging<M: Model>(
            c: $inst,
            on: $bool,
            n: usize,
            cats: *const *const ::std::ffi::c_char,
        ) -> $status {
            use $crate::ffi::CBoolean as _;
            // SAFETY: the caller's contract.
            unsafe { with::<M>(c, |inst| status($crate::ffi::set_debug_logging(&mut inst.core, on.is_true(), n, cats))) }
        }
        /// # Safety
        /// See `with`; `s` is NULL or points to an FMU state handle.
        pub unsafe fn get_fmu_state<M: Model>(c: $inst, s: *mut *mut ::std::ffi::c_void) -> $status {
            // SAFETY: the caller's contract.
            unsafe { with::<M>(c, |inst| status($crate::ffi::get_fmu_state(&mut inst.core, s))) }
        }
        /// # Safety
        /// See `with`.
        pub unsafe fn set_fmu_state<M: Model>(c: $inst, s: *mut ::std::ffi::c_void) -> $status {
            // SAFETY: the caller's contract.
            unsafe { with::<M>(c, |inst| status($crate::ffi::set_fmu_state(&mut inst.core, s))) }
        }
        /// # Safety
        /// See `with`; `s` is NULL or points to an FMU state handle.
        pub unsafe fn free_fmu_state<M: Model>(c: $inst, s: *mut *mut ::std::ffi::c_void) -> $status {
            // SAFETY: the caller's contract.
            unsafe { with::<M>(c, |inst| status($crate::ffi::free_fmu_state(&mut inst.core, s))) }
        }
        /// # Safety
        /// See `with`; `size` is NULL or writable.
        pub unsafe fn serialized_fmu_state_size<M: Model>(
            c: $inst,
            s: *mut ::std::ffi::c_void,
            size: *mut usize,
        ) -> $status {
            // SAFETY: the caller's contract.
            unsafe { with::<M>(c, |inst| status($crate::ffi::serialized_fmu_state_size(&mut inst.core, s, size))) }
        }
        /// # Safety
        /// See `with`; `buf` is NULL or holds `size` writable bytes.
        pub unsafe fn serialize_fmu_state<M: Model>(
            c: $inst,
            s: *mut ::std::ffi::c_void,
            buf: *mut $byte,
            size: usize,
        ) -> $status {
            // SAFETY: the caller's contract.
            unsafe { with::<M>(c, |inst| status($crate::ffi::serialize_fmu_state(&mut inst.core, s, buf.cast(), size))) }
        }
        /// # Safety
        /// See `with`; `buf` is NULL or holds `size` bytes; `s` is NULL or writable.
        pub unsafe fn deserialize_fmu_state<M: Model>(
            c: $inst,
            buf: *const $byte,
            size: usize,
            s: *mut *mut ::std::ffi::c_void,
        ) -> $status {
            // SAFETY: the caller's contract.
            unsafe {
                with::<M>(c, |inst| status($crate::ffi::deserialize_fmu_state(&mut inst.core, buf.cast(), size, s)))
            }
        }
        /// # Safety
        /// See `with`; the two flags are NULL or writable.
        pub unsafe fn completed_integrator_step<M: Model>(
            c: $inst,
            _no_set_fmu_state_prior: $bool,
            enter_event_mode: *mut $bool,
            terminate: *mut $bool,
        ) -> $status {
            // SAFETY: the caller's contract.
            unsafe {
                with::<M>(c, |inst| {
                    status($crate::ffi::completed_integrator_step(&mut inst.core, enter_event_mode, terminate))
                })
            }
        }
        /// # Safety
        /// See `with`; `x` points to `n` values.
        pub unsafe fn set_continuous_states<M: Model>(c: $inst, x: *const f64, n: usize) -> $status {
            // SAFETY: the caller's contract.
            unsafe { with::<M>(c, |inst| status($crate::ffi::set_continuous_states(&mut inst.core, x, n))) }
        }
        $crate::shared_calls!(@vector $inst => $status; get_derivatives GetDerivatives);
        $crate::shared_calls!(@vector $inst => $status; get_event_indicators GetEventIndicators);
        $crate::shared_calls!(@vector $inst => $status; get_continuous_states GetContinuousStates);
        $crate::shared_calls!(@vector $inst => $status; get_nominals_of_continuous_states GetNominals);
    };
    (@vector $inst:ty => $status:ty; $name:ident $call:ident) => {
        /// # Safety
        /// See `with`; `x` points to `n` writable values.
        pub unsafe fn $name<M: Model>(c: $inst, x: *mut f64, n: usize) -> $status {
            // SAFETY: the caller's contract.
            unsafe {
                with::<M>(c, |inst| status($crate::ffi::get_vector(&mut inst.core, $crate::Call::$call, x, n)))
            }
        }
    };
}

/// Declares the exported `extern "C"` entry points of a standard, each a forward to its ffi
/// function: `fn fmi2X(args of the header) -> status = call;`. The signatures stay with the
/// standard's crate (which checks each against the header's typedef); the shape of the
/// forward (unmangled symbol, one unsafe call under the importer's contract) is written once.
#[macro_export]
macro_rules! entry_points {
    ($(fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? = $call:expr;)*) => {
        $(
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) $(-> $ret)? {
                // SAFETY: the importer passes the arguments as the standard's header defines
                // them, and the forward's contract is the header's.
                unsafe { $call }
            }
        )*
    };
}

/// Declares the nine Model Exchange entry points that FMI 2.0 and 3.0 define alike (the same
/// arguments in the same order; their names and C types differ), each a forward to the function
/// of the same job in the standard's ffi module `$ffi`, and each checked against its typedef in
/// the standard's header: `[symbol typedef]` in the order EnterEventMode,
/// EnterContinuousTimeMode, CompletedIntegratorStep, SetTime, SetContinuousStates, the
/// derivatives, GetEventIndicators, GetContinuousStates, GetNominalsOfContinuousStates.
#[macro_export]
macro_rules! me_entry_points {
    (
        $m:ty, $ffi:ident; $inst:ty => $status:ty; real: $real:ty, boolean: $bool:ty;
        $([$name:ident $typedef:ident])*
    ) => {
        $crate::me_entry_points!(@ $m, $ffi; $inst => $status; $real, $bool; $($name)*);
        $(const _: $typedef = Some($name);)*
    };
    (@ $m:ty, $ffi:ident; $inst:ty => $status:ty; $real:ty, $bool:ty;
        $event:ident $continuous:ident $completed:ident $time:ident $set_x:ident
        $dx:ident $z:ident $x:ident $nominals:ident) => {
        $crate::entry_points! {
            fn $event(c: $inst) -> $status = $ffi::enter_event_mode::<$m>(c);
            fn $continuous(c: $inst) -> $status = $ffi::enter_continuous_time_mode::<$m>(c);
            fn $completed(c: $inst, np: $bool, ev: *mut $bool, term: *mut $bool) -> $status
                = $ffi::completed_integrator_step::<$m>(c, np, ev, term);
            fn $time(c: $inst, t: $real) -> $status = $ffi::set_time::<$m>(c, t);
            fn $set_x(c: $inst, x: *const $real, n: usize) -> $status = $ffi::set_continuous_states::<$m>(c, x, n);
            fn $dx(c: $inst, v: *mut $real, n: usize) -> $status = $ffi::get_derivatives::<$m>(c, v, n);
            fn $z(c: $inst, v: *mut $real, n: usize) -> $status = $ffi::get_event_indicators::<$m>(c, v, n);
            fn $x(c: $inst, v: *mut $real, n: usize) -> $status = $ffi::get_continuous_states::<$m>(c, v, n);
            fn $nominals(c: $inst, v: *mut $real, n: usize) -> $status
                = $ffi::get_nominals_of_continuous_states::<$m>(c, v, n);
        }
    };
}

/// Declares the forwards of a standard's ffi module that need no pointer but the instance:
/// `pub unsafe fn name<M: Model>(c, args) -> status`, which runs `inst.method(exprs)` on the
/// instance behind `c` through the module's `with` (NULL, a foreign pointer, a panic) and maps
/// the result with the module's `status`. The module has `with`, `status` and `Model` in scope.
#[macro_export]
macro_rules! forwards {
    (
        $inst:ty => $status:ty;
        $($(#[$meta:meta])* fn $name:ident($($a:ident: $t:ty),* $(,)?) = $method:ident($($e:expr),* $(,)?);)*
    ) => {
        $(
            $(#[$meta])*
            ///
            /// # Safety
            /// `c` is NULL or an instance of this module not yet freed (see `with`).
            pub unsafe fn $name<M: Model>(c: $inst, $($a: $t),*) -> $status {
                // SAFETY: the caller's contract.
                unsafe { with::<M>(c, |inst| status(inst.$method($($e),*))) }
            }
        )*
    };
}
