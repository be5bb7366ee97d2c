// The web board's only script: sort the table by a clicked header, filter rows by track and group.
(function () {
  "use strict";
  function cellValue(row, index, type) {
    var raw = row.cells[index].getAttribute("data-value");
    if (type === "number") {
      var v = parseFloat(raw);
      return isNaN(v) ? null : v;
    }
    return (raw || "").toLowerCase();
  }
  function sortBy(table, index, type, header) {
    var body = table.tBodies[0];
    var descending = !header.classList.contains("sorted-desc");
    if (type === "text" && !header.classList.contains("sorted-asc") && !header.classList.contains("sorted-desc")) {
      descending = false;  // names sort A-Z first, scores best-first
    }
    var rows = Array.prototype.slice.call(body.rows);
    rows.sort(function (a, b) {
      var x = cellValue(a, index, type), y = cellValue(b, index, type);
      if (x === null || x === "") return (y === null || y === "") ? 0 : 1;  // empty cells last
      if (y === null || y === "") return -1;
      var order = x < y ? -1 : (x > y ? 1 : 0);
      return descending ? -order : order;
    });
    rows.forEach(function (r) { body.appendChild(r); });
    Array.prototype.forEach.call(table.tHead.rows[0].cells, function (th) {
      th.classList.remove("sorted-asc", "sorted-desc");
    });
    header.classList.add(descending ? "sorted-desc" : "sorted-asc");
  }
  function applyFilters() {
    var shown = {};
    document.querySelectorAll("#filters input").forEach(function (box) {
      shown[box.getAttribute("data-filter") + ":" + box.value] = box.checked;
    });
    document.querySelectorAll("#board tbody tr").forEach(function (row) {
      var track = shown["track:" + row.getAttribute("data-track")] !== false;
      var group = row.getAttribute("data-group");
      var inGroup = group !== "other" || shown["group:other"] === true;
      row.hidden = !(track && inGroup);
    });
  }
  document.querySelectorAll("table.sortable").forEach(function (table) {
    Array.prototype.forEach.call(table.tHead.rows[0].cells, function (th, index) {
      th.addEventListener("click", function () { sortBy(table, index, th.getAttribute("data-type"), th); });
    });
  });
  document.querySelectorAll("#filters input").forEach(function (box) {
    box.addEventListener("change", applyFilters);
  });
  if (document.getElementById("filters")) applyFilters();
})();
