#pragma once
// Placeholder: the simulator parameters land with the hw/ work.
namespace prefpush::hw {}
