// SPDX-License-Identifier: BSD-3-Clause
// KernelFeedback — real-time optimal feedback control with kernel surrogates.
#ifndef KFB_MACROS_HPP_
#define KFB_MACROS_HPP_

/// \file
/// \brief Library-wide macros.
///
/// `KFB_DECLARE_EXTERN_TEMPLATE_CLASS(X)` ends every header of a class template `XTpl`: when the
/// consumer links `KernelFeedback::kfb` (which defines `KFB_EXPLICIT_INSTANTIATION`) it declares
/// `extern template class X<double>;`, so the double instantiation compiled into libkfb is used
/// instead of being instantiated again. A consumer of `KernelFeedback::headers` alone gets plain
/// header-only behaviour for every scalar type. `KFB_DECLARE_EXTERN_TEMPLATE_STRUCT` is the same
/// for templates declared `struct` (the class-key must match, or clang warns).
#ifdef KFB_EXPLICIT_INSTANTIATION
#define KFB_DECLARE_EXTERN_TEMPLATE_CLASS(X) extern template class X<double>;
#define KFB_DECLARE_EXTERN_TEMPLATE_STRUCT(X) extern template struct X<double>;
#else
#define KFB_DECLARE_EXTERN_TEMPLATE_CLASS(X)
#define KFB_DECLARE_EXTERN_TEMPLATE_STRUCT(X)
#endif

#endif  // KFB_MACROS_HPP_
