// PCL_VOTE3DEEP_EXPORTS: marks what the pcl_vote3deep libraries export, as PCL_EXPORTS does for
// PCL's -- here symbol visibility "default" with GCC and Clang, so that the explicit
// instantiations of the point-type templates stay visible from a build with hidden visibility.
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define PCL_VOTE3DEEP_EXPORTS __attribute__((visibility("default")))
#else
#define PCL_VOTE3DEEP_EXPORTS
#endif
