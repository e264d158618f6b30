//! `export_fmu!(Model)`: the 34 FMI 2.0 Co-Simulation entry points of one FMU.
//!
//! Each FMU crate in `fmu/` is this one line. Every function's signature is checked at
//! compile time against the `fmi2…TYPE` alias of `fmi-sys`.

/// Exports the complete FMI 2.0 Co-Simulation C API for a [`crate::fmi::CouplingModel`].
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        mod fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use $crate::fmi::abi;
            use $crate::fmi_sys::fmi2::*;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                abi::get_types_platform()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                abi::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: fmi2Type,
                guid: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::instantiate::<M>(name, ty, guid, resources, functions, visible, logging_on) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::free_instance::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_defined: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::setup_experiment::<M>(c, tol_defined, tol, start, stop_defined, stop) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::enter_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::exit_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::terminate::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::reset::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::get_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::get_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                _v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::no_variables_of_type::<M>(c, "fmi2GetBoolean", vr, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                _v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::no_variables_of_type::<M>(c, "fmi2GetString", vr, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::set_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::set_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                _v: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::no_variables_of_type::<M>(c, "fmi2SetBoolean", vr, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                _v: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::no_variables_of_type::<M>(c, "fmi2SetString", vr, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::get_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::set_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::free_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::serialized_size::<M>(c, s, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                buf: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::serialize::<M>(c, s, buf, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                buf: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::deserialize::<M>(c, buf, size, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _u: *const fmi2ValueReference,
                _nu: usize,
                _k: *const fmi2ValueReference,
                _nk: usize,
                _dk: *const fmi2Real,
                _du: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::not_provided::<M>(c, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative is false") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe {
                    abi::not_provided::<M>(c, "fmi2SetRealInputDerivatives", "canInterpolateInputs is false: set the rate inputs instead")
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::not_provided::<M>(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(c: fmi2Component, t: fmi2Real, h: fmi2Real, no_prior: fmi2Boolean) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::do_step::<M>(c, t, h, no_prior) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::not_provided::<M>(c, "fmi2CancelStep", "steps are never asynchronous (canRunAsynchronuously is false)") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::get_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Real) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::get_real_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, _k: fmi2StatusKind, _v: *mut fmi2Integer) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::not_provided::<M>(c, "fmi2GetIntegerStatus", "no Integer status is defined by FMI 2.0") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Boolean) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::get_boolean_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, _k: fmi2StatusKind, _v: *mut fmi2String) -> fmi2Status {
                // SAFETY: arguments forwarded under the FMI host contract.
                unsafe { abi::not_provided::<M>(c, "fmi2GetStringStatus", "steps are never pending, so there is no status text") }
            }

            // Compile-time check of every signature against the standard's headers.
            const _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
            const _: fmi2GetVersionTYPE = Some(fmi2GetVersion);
            const _: fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
            const _: fmi2InstantiateTYPE = Some(fmi2Instantiate);
            const _: fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
            const _: fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
            const _: fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
            const _: fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
            const _: fmi2TerminateTYPE = Some(fmi2Terminate);
            const _: fmi2ResetTYPE = Some(fmi2Reset);
            const _: fmi2GetRealTYPE = Some(fmi2GetReal);
            const _: fmi2GetIntegerTYPE = Some(fmi2GetInteger);
            const _: fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
            const _: fmi2GetStringTYPE = Some(fmi2GetString);
            const _: fmi2SetRealTYPE = Some(fmi2SetReal);
            const _: fmi2SetIntegerTYPE = Some(fmi2SetInteger);
            const _: fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
            const _: fmi2SetStringTYPE = Some(fmi2SetString);
            const _: fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
            const _: fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
            const _: fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
            const _: fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
            const _: fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
            const _: fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
            const _: fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
            const _: fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
            const _: fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
            const _: fmi2DoStepTYPE = Some(fmi2DoStep);
            const _: fmi2CancelStepTYPE = Some(fmi2CancelStep);
            const _: fmi2GetStatusTYPE = Some(fmi2GetStatus);
            const _: fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
            const _: fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
            const _: fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
            const _: fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
        }
    };
}
