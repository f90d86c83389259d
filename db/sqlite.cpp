#include "sqlite.hpp"

#include "core/errors.hpp"

namespace gouge::db {

Connection::Connection(const std::string& path, bool read_only) : path_(path) {
    const int flags = read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
    if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
        const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
        sqlite3_close(db_);
        db_ = nullptr;
        throw IoError(path + ": cannot open the database: " + msg);
    }
    sqlite3_busy_timeout(db_, 5000);
    if (!read_only) {
        exec("PRAGMA journal_mode=WAL");
        exec("PRAGMA synchronous=FULL");
    }
    exec("PRAGMA foreign_keys=ON");
}

Connection::~Connection() {
    sqlite3_close(db_);
}

void Connection::fail(const std::string& what) const {
    throw IoError(path_ + ": " + what + ": " + sqlite3_errmsg(db_));
}

void Connection::exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
        const std::string msg = err ? err : "unknown error";
        sqlite3_free(err);
        throw IoError(path_ + ": " + msg);
    }
}

Statement::Statement(Connection& c, const std::string& sql) : c_(c) {
    if (sqlite3_prepare_v2(c.handle(), sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK)
        c.fail("cannot prepare '" + sql.substr(0, 60) + "'");
}

Statement::~Statement() {
    sqlite3_finalize(stmt_);
}

Statement& Statement::bind(int i, const Value& v) {
    int rc = SQLITE_OK;
    if (std::holds_alternative<std::nullptr_t>(v))
        rc = sqlite3_bind_null(stmt_, i);
    else if (auto* n = std::get_if<std::int64_t>(&v))
        rc = sqlite3_bind_int64(stmt_, i, *n);
    else if (auto* d = std::get_if<double>(&v))
        rc = sqlite3_bind_double(stmt_, i, *d);
    else {
        const std::string& s = std::get<std::string>(v);
        rc = sqlite3_bind_text(stmt_, i, s.c_str(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
    }
    if (rc != SQLITE_OK) c_.fail("cannot bind parameter " + std::to_string(i));
    return *this;
}

Statement& Statement::bind_all(const std::vector<Value>& values) {
    for (size_t k = 0; k < values.size(); ++k) bind(static_cast<int>(k + 1), values[k]);
    return *this;
}

bool Statement::step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    c_.fail("statement failed");
}

void Statement::run() {
    while (step()) {
    }
}

void Statement::reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
}

int Statement::columns() const {
    return sqlite3_column_count(stmt_);
}
std::string Statement::name(int col) const {
    return sqlite3_column_name(stmt_, col);
}

std::string Statement::text(int col) const {
    const auto* t = sqlite3_column_text(stmt_, col);
    return t ? reinterpret_cast<const char*>(t) : "";
}

Value Statement::value(int col) const {
    switch (sqlite3_column_type(stmt_, col)) {
    case SQLITE_INTEGER:
        return integer(col);
    case SQLITE_FLOAT:
        return real(col);
    case SQLITE_NULL:
        return nullptr;
    default:
        return text(col);
    }
}

Transaction::Transaction(Connection& c) : c_(c) {
    c_.exec("BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
    if (!done_) {
        try {
            c_.exec("ROLLBACK");
        } catch (...) {
        }
    }
}

void Transaction::commit() {
    c_.exec("COMMIT");
    done_ = true;
}

}  // namespace gouge::db
