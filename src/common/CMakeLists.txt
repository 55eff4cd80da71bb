# common: what every module shares and none owns, header-only -- order statistics (median,
# nearest-rank percentile, interpolated quantile: order_statistics.h) and the one "%g" spelling
# of numbers in messages (number_text.h).  The bottom of the module order.
vote3deep_add_module(common)
