#include "jpeg_round_trip.hpp"

#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include <jpeglib.h>

namespace yolotag::sim {
namespace {

// libjpeg reports errors through error_exit, which must not return: jump back to the caller
// (the default handler exits the process).
struct ErrorManager {
  jpeg_error_mgr pub;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void on_error(j_common_ptr cinfo) {
  auto* err = reinterpret_cast<ErrorManager*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, err->message);
  std::longjmp(err->jump, 1);
}

// Replicates the last column and row of each plane into its padding: the codec reads whole
// 8x8 blocks, and the padding must look like the image's edge (as an encoder's own would).
void fill_padding(PlanarImage* image) {
  for (int i = 0; i < image->plane_count(); ++i) {
    cv::Mat& buf = image->padded_plane(i);
    const cv::Mat& plane = image->plane(i);
    std::uint8_t* base = buf.ptr<std::uint8_t>(0);
    for (int y = 0; y < plane.rows; ++y) {
      std::uint8_t* row = base + y * buf.step[0];
      std::fill(row + plane.cols, row + buf.cols, row[plane.cols - 1]);
    }
    for (int y = plane.rows; y < buf.rows; ++y)
      std::copy_n(base + (plane.rows - 1) * buf.step[0], buf.cols, base + y * buf.step[0]);
  }
}

// Row pointers of one iMCU row (rows_per_call[i] rows of plane i starting at iMCU row m).
struct RowTable {
  std::vector<JSAMPROW> rows[3];
  JSAMPARRAY arrays[3];
};

void point_rows(PlanarImage* image, int imcu, const int rows_per_call[3], RowTable* t) {
  for (int i = 0; i < image->plane_count(); ++i) {
    cv::Mat& buf = image->padded_plane(i);
    t->rows[i].resize(rows_per_call[i]);
    for (int r = 0; r < rows_per_call[i]; ++r) t->rows[i][r] = buf.ptr<std::uint8_t>(imcu * rows_per_call[i] + r);
    t->arrays[i] = t->rows[i].data();
  }
}

// The whole round trip; returns false with err->message set on a codec error. No C++ object
// with a destructor may live between setjmp and longjmp here, hence the caller-owned tables.
bool round_trip(PlanarImage* image, int quality, ErrorManager* err, RowTable* table, unsigned char** buffer) {
  jpeg_compress_struct c;
  jpeg_decompress_struct d;
  bool c_created = false, d_created = false;
  c.err = jpeg_std_error(&err->pub);
  d.err = &err->pub;
  err->pub.error_exit = on_error;
  if (setjmp(err->jump)) {
    if (c_created) jpeg_destroy_compress(&c);
    if (d_created) jpeg_destroy_decompress(&d);
    return false;
  }
  const int planes = image->plane_count();
  const bool chroma = image->has_chroma();
  // Rows per jpeg_write_raw_data call: one iMCU row, 8 rows times the vertical sampling factor.
  const int rows_per_call[3] = {chroma ? 16 : 8, 8, 8};

  jpeg_create_compress(&c);
  c_created = true;
  unsigned long size = 0;
  jpeg_mem_dest(&c, buffer, &size);
  c.image_width = static_cast<JDIMENSION>(image->width());
  c.image_height = static_cast<JDIMENSION>(image->height());
  c.input_components = planes;
  c.in_color_space = chroma ? JCS_YCbCr : JCS_GRAYSCALE;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, quality, TRUE);
  c.raw_data_in = TRUE;
  c.dct_method = JDCT_IFAST;
  if (chroma) {
    c.comp_info[0].h_samp_factor = c.comp_info[0].v_samp_factor = 2;
    for (int k = 1; k < 3; ++k) c.comp_info[k].h_samp_factor = c.comp_info[k].v_samp_factor = 1;
  }
  jpeg_start_compress(&c, TRUE);
  for (int m = 0; c.next_scanline < c.image_height; ++m) {
    point_rows(image, m, rows_per_call, table);
    jpeg_write_raw_data(&c, table->arrays, static_cast<JDIMENSION>(rows_per_call[0]));
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  c_created = false;

  jpeg_create_decompress(&d);
  d_created = true;
  jpeg_mem_src(&d, *buffer, size);
  jpeg_read_header(&d, TRUE);
  d.raw_data_out = TRUE;
  d.dct_method = JDCT_IFAST;
  d.out_color_space = chroma ? JCS_YCbCr : JCS_GRAYSCALE;
  jpeg_start_decompress(&d);
  for (int m = 0; d.output_scanline < d.output_height; ++m) {
    point_rows(image, m, rows_per_call, table);
    jpeg_read_raw_data(&d, table->arrays, static_cast<JDIMENSION>(rows_per_call[0]));
  }
  jpeg_finish_decompress(&d);
  jpeg_destroy_decompress(&d);
  return true;
}

}  // namespace

void jpeg_round_trip(PlanarImage* image, int quality) {
  fill_padding(image);
  ErrorManager err;
  RowTable table;
  unsigned char* buffer = nullptr;
  const bool ok = round_trip(image, quality, &err, &table, &buffer);
  std::free(buffer);
  if (!ok) throw std::runtime_error(std::string("JPEG round trip failed: ") + err.message);
}

}  // namespace yolotag::sim
