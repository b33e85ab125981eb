//! The quirky test FMU's binary: `gdmi-quirky`'s model behind the FMI 2.0 C API. Only
//! this cdylib exports the `fmi2*` symbols, so crates that need the model's
//! descriptions (the packer) link `gdmi-quirky` without them.

use gdmi_quirky::QuirkyFmu;

gdmi_fmu_export::export_fmi2!(QuirkyFmu);

/// Run by the dynamic loader when the library is loaded: the fault on load, if armed.
#[used]
#[link_section = ".init_array"]
static ON_LOAD: extern "C" fn() = on_load;

extern "C" fn on_load() {
    gdmi_quirky::fault::on_load();
}
