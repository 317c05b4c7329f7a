"""vibrolab — a vibration-engineering toolkit.

Public names are resolved lazily (PEP 562) so that ``import vibrolab`` and the CLI start fast:
heavy modules load on first use only.
"""

from importlib import import_module

__version__ = "0.1.0"

# public name -> "module:attribute"
_PUBLIC = {
    # foundation
    "VibrolabError": "vibrolab.exceptions:VibrolabError",
    "ModelError": "vibrolab.exceptions:ModelError",
    "SignalError": "vibrolab.exceptions:SignalError",
    "UnitError": "vibrolab.exceptions:UnitError",
    "ParameterError": "vibrolab.exceptions:ParameterError",
    "SolverError": "vibrolab.exceptions:SolverError",
    "parse_quantity": "vibrolab.units:parse_quantity",
    "SDOF": "vibrolab.sdof:SDOF",
    "magnification_factor": "vibrolab.sdof:magnification_factor",
    "phase_angle": "vibrolab.sdof:phase_angle",
    "transmissibility": "vibrolab.sdof:transmissibility",
    "normalized_unbalance_amplitude": "vibrolab.sdof:normalized_unbalance_amplitude",
    # models
    "System": "vibrolab.model.system:System",
    "Element": "vibrolab.model.system:Element",
    "Model": "vibrolab.model.builder:Model",
    "load_model": "vibrolab.io.model_file:load_model",
    "save_model": "vibrolab.io.model_file:save_model",
    # analysis
    "modal_analysis": "vibrolab.analysis.modal:modal_analysis",
    "frequency_response": "vibrolab.analysis.frequency:frequency_response",
    "simulate": "vibrolab.analysis.time:simulate",
    "LinearSolver": "vibrolab.analysis.time:LinearSolver",
    "simulate_nonlinear": "vibrolab.analysis.nonlinear:simulate_nonlinear",
    "random_response": "vibrolab.analysis.random:random_response",
    "truncated_frequency_response": "vibrolab.analysis.truncated_frf:truncated_frequency_response",
    # vehicle ride
    "iso8608_road": "vibrolab.vehicle.road:iso8608_road",
    "ride_random": "vibrolab.vehicle.ride:ride_random",
    "ride_time_response": "vibrolab.vehicle.ride:ride_time_response",
    "ride_sweep": "vibrolab.vehicle.sweep:ride_sweep",
    "weighting_magnitude": "vibrolab.vehicle.comfort:weighting_magnitude",
    # signals
    "read_signal": "vibrolab.io.signals:read_signal",
    "Signal": "vibrolab.io.signals:Signal",
    "amplitude_spectrum": "vibrolab.signal.spectrum:amplitude_spectrum",
    "psd": "vibrolab.signal.psd:psd",
    "spectrogram": "vibrolab.signal.psd:spectrogram",
    "features": "vibrolab.signal.features:features",
    "integrate": "vibrolab.signal.integrate:integrate",
    "differentiate": "vibrolab.signal.integrate:differentiate",
    "bandpass": "vibrolab.signal.filters:bandpass",
    "FRFEstimator": "vibrolab.identify.frf_estimation:FRFEstimator",
    "estimate_frf": "vibrolab.identify.frf_estimation:estimate_frf",
    "LSCF": "vibrolab.identify.lscf:LSCF",
    "lscf": "vibrolab.identify.lscf:lscf",
    "sdof_curve_fit": "vibrolab.identify.curve_fit:sdof_curve_fit",
    "circle_fit": "vibrolab.identify.circle_fit:circle_fit",
    # monitoring
    "diagnose": "vibrolab.monitoring.diagnose:diagnose",
    "diagnose_channels": "vibrolab.monitoring.multichannel:diagnose_channels",
    "load_machine": "vibrolab.monitoring.machine:load_machine",
    "fault_frequencies": "vibrolab.monitoring.faults:fault_frequencies",
    "bearing_frequencies": "vibrolab.monitoring.faults:bearing_frequencies",
    "History": "vibrolab.history.api:History",
    "equations_of_motion": "vibrolab.symbolic:equations_of_motion",
    # results users meet (type checks, isinstance)
    "ModalResult": "vibrolab.analysis.modal:ModalResult",
    "FrequencyResponse": "vibrolab.analysis.frequency:FrequencyResponse",
    "TimeResponse": "vibrolab.analysis.time:TimeResponse",
    "RandomResponse": "vibrolab.analysis.random:RandomResponse",
    "RideMetrics": "vibrolab.vehicle.ride:RideMetrics",
    # excitation shapes (inputs of simulate / simulate_nonlinear)
    "Harmonic": "vibrolab.analysis.excitation:Harmonic",
    "Step": "vibrolab.analysis.excitation:Step",
    "Ramp": "vibrolab.analysis.excitation:Ramp",
    "RectangularPulse": "vibrolab.analysis.excitation:RectangularPulse",
    "HalfSinePulse": "vibrolab.analysis.excitation:HalfSinePulse",
    "Impulse": "vibrolab.analysis.excitation:Impulse",
    "Sweep": "vibrolab.analysis.excitation:Sweep",
    "RandomPSD": "vibrolab.analysis.excitation:RandomPSD",
    "Sampled": "vibrolab.analysis.excitation:Sampled",
    "BaseAcceleration": "vibrolab.analysis.excitation:BaseAcceleration",
    # nonlinear elements (simulate_nonlinear)
    "CubicSpring": "vibrolab.analysis.nonlinear:CubicSpring",
    "PiecewiseLinearSpring": "vibrolab.analysis.nonlinear:PiecewiseLinearSpring",
    "Gap": "vibrolab.analysis.nonlinear:Gap",
    "CoulombFriction": "vibrolab.analysis.nonlinear:CoulombFriction",
    "BilinearDamper": "vibrolab.analysis.nonlinear:BilinearDamper",
    "QuadraticDamper": "vibrolab.analysis.nonlinear:QuadraticDamper",
    # defaults and spec strings
    "default_time_step": "vibrolab.analysis.defaults:default_time_step",
    "default_duration": "vibrolab.analysis.defaults:default_duration",
    "default_frequency_range_hz": "vibrolab.analysis.defaults:default_frequency_range_hz",
    "parse_road": "vibrolab.grammars.road:parse_road",
    "parse_excitation": "vibrolab.grammars.excitation:parse_spec",
    # vehicle roads and one-call ride
    "ride": "vibrolab.vehicle.ride:ride",
    "ride_assessment": "vibrolab.vehicle.assessment:ride_assessment",
    "road_for_vehicle": "vibrolab.vehicle.assessment:road_for_vehicle",
    "bump": "vibrolab.vehicle.road:bump",
    "pothole": "vibrolab.vehicle.road:pothole",
    "speed_bump": "vibrolab.vehicle.road:speed_bump",
    "SineRoad": "vibrolab.vehicle.road:SineRoad",
    "read_road_csv": "vibrolab.vehicle.road:read_road_csv",
    # identification from measurements
    "damping_from_decay": "vibrolab.identify.logdec:damping_from_decay",
    "damping_from_half_power": "vibrolab.identify.half_power:damping_from_half_power",
    "isolator_design": "vibrolab.sdof:isolator_design",
    # the workbench in a notebook
    "explore": "vibrolab.app.notebook:explore",
    # rotating machinery
    "load_rotor": "vibrolab.io.rotor_file:load_rotor",
    "Rotor": "vibrolab.rotor.model:Rotor",
    "campbell": "vibrolab.rotor.campbell:campbell",
    "unbalance_response": "vibrolab.rotor.unbalance:unbalance_response",
}

__all__ = sorted(_PUBLIC) + ["__version__"]


def __getattr__(name):
    target = _PUBLIC.get(name)
    if target is None:
        raise AttributeError(f"module 'vibrolab' has no attribute {name!r}")
    module, attr = target.split(":")
    value = getattr(import_module(module), attr)
    globals()[name] = value
    return value


def __dir__():
    return __all__
