# LibTorch: the CPU build from Debian by default, a CUDA build via -DCMAKE_PREFIX_PATH=/path/to/libtorch.
find_package(Torch REQUIRED)

# One precompiled <torch/torch.h>, built once and reused by every LibTorch target.
add_library(ddvnb_torch_pch STATIC ${CMAKE_CURRENT_LIST_DIR}/torch_pch.cc)
target_link_libraries(ddvnb_torch_pch PUBLIC ${TORCH_LIBRARIES})
target_precompile_headers(ddvnb_torch_pch PRIVATE <torch/torch.h>)

function(ddvnb_use_torch target)
  target_link_libraries(${target} PUBLIC ${TORCH_LIBRARIES})
  target_precompile_headers(${target} REUSE_FROM ddvnb_torch_pch)
endfunction()
