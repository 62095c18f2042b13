#pragma once
// The viewer's own file dialog (File > Open session / Open database, Ctrl+O): a modal ImGui popup
// with the current folder's listing (folders first, then files matching the filter, e.g. *.hsession),
// a path field (Enter opens a typed file or goes to a typed folder), "all files", recent files of the
// kind, Open / Cancel, and the error of the last failed open shown in red inside the dialog (the app
// keeps running; the previous document stays open).
//
// Items named for input scripts (widgets/input_script.hpp): file_browser.entry.<name> (a listing row,
// "..": the parent folder), file_browser.recent.<i>, file_browser.open, file_browser.cancel.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/common/result.hpp"

namespace haptoscope::widgets {

struct DirEntry {
  std::string name;  // file or folder name ("..": the parent)
  bool directory = false;
};

// The entries of `dir`: ".." (unless at the root), folders, then files whose extension is `extension`
// (e.g. ".hsession"; empty: every file), each group sorted by name; hidden (dot) entries left out.
// An unreadable folder is an error naming it.
[[nodiscard]] Result<std::vector<DirEntry>> list_directory(const std::filesystem::path& dir,
                                                           const std::string& extension);

struct FileBrowser {
  std::string title = "Open";           // popup title, e.g. "Open session"
  std::string extension = ".hsession";  // the filter
  std::filesystem::path dir;            // the folder listed
  std::string path_field;               // the path text field
  std::string selected;                 // the selected entry's name
  std::string error;                    // the last error (listing or open), shown in red
  bool show_all = false;                // ignore the filter
  std::vector<std::string> recent;      // recent files of this kind (newest first)
  bool open_requested = false;          // open the popup on the next draw

  // Prepares the dialog: lists the folder of `start` (a file or folder; empty: the working folder).
  void open(std::string dialog_title, std::string filter, const std::string& start,
            std::vector<std::string> recent_files);
};

// Draws the popup when open. `open_file` is called with the chosen path; an error keeps the dialog
// open with the message, success closes it.
void draw_file_browser(FileBrowser& browser, const std::function<Status(const std::string&)>& open_file);

}  // namespace haptoscope::widgets
